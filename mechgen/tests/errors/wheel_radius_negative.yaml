# A wheel of negative radius (an expression).
# expect: 11:57
format: 1
name: car
space: planar
parameters:
  r: 0.3
mobile_base:
  wheels:
    rear:  { kind: fixed, position: [0, 0], radius: r }
    front: { kind: steered, position: [1.2, 0], radius: -r }
