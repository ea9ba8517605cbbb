# A wheel of radius 0.
# expect: 8:71
format: 1
name: diff
space: planar
mobile_base:
  wheels:
    left:  { kind: fixed, position: [0, 0.2], orientation: 0, radius: 0 }
    right: { kind: fixed, position: [0, -0.2], orientation: 0, radius: 0.05 }
