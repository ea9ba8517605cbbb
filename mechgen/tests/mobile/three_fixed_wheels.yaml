# Three fixed wheels whose axles do not meet in one point: no motion is
# possible (rank C1* = 3, degree of mobility 0).
format: 1
name: three_fixed_wheels
space: planar
mobile_base:
  wheels:
    a: { kind: fixed, position: [0.3, 0], orientation: 0, radius: 0.05 }
    b: { kind: fixed, position: [-0.2, 0.2], orientation: deg(60), radius: 0.05 }
    c: { kind: fixed, position: [-0.2, -0.3], orientation: deg(-50), radius: 0.05 }
