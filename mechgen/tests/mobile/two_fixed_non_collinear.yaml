# Two fixed wheels on non-collinear axles: the axles meet in one point and the
# body can still turn about it (rank C1* = 2, degree of mobility 1).
format: 1
name: two_fixed_non_collinear
space: planar
mobile_base:
  wheels:
    front: { kind: fixed, position: [0.5, 0], orientation: deg(30), radius: 0.1 }
    rear:  { kind: fixed, position: [0, 0], orientation: 0, radius: 0.1 }
