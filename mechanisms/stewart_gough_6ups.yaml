format: 1
name: stewart_gough_6ups
description: >-
  Spatial 6-UPS Stewart-Gough platform: six legs, each a passive universal joint
  at the base, an active prismatic joint along the leg and a passive spherical
  joint at the platform. Home: platform frame at (0, 0, 1) with R = I.
space: spatial
parameters:
  rb: 1.0                      # radius of the base points B_i
  rp: 0.5                      # radius of the platform points a_i
  h: 1.0                       # platform height at home
  b: [deg(-15), deg(15), deg(105), deg(135), deg(225), deg(255)]
  p: [deg(-45), deg(45), deg(75), deg(165), deg(195), deg(285)]
repeat:
  - for: { i: 1..6 }
    joints:
      u{i}: { type: universal, home: [0, 0] }
      d{i}:
        type: prismatic
        actuated: true
        # along the leg at home: a_i + (0, 0, h) - B_i (the reader normalises it)
        axis: ["rp * cos(p[i]) - rb * cos(b[i])", "rp * sin(p[i]) - rb * sin(b[i])", h]
        home: sqrt((rp * cos(p[i]) - rb * cos(b[i]))^2 + (rp * sin(p[i]) - rb * sin(b[i]))^2 + h^2)
      s{i}: { type: spherical, home: [0, 0, 0] }
    chains:
      leg{i}:
        - translate: ["rb * cos(b[i])", "rb * sin(b[i])", 0]
        - joint: u{i}
        - joint: d{i}
        - joint: s{i}
        - translate: ["-rp * cos(p[i])", "-rp * sin(p[i])", 0]   # a_i to the platform frame
closures:
  - chains: [leg1, leg2, leg3, leg4, leg5, leg6]
    constrain: pose
end_effector: leg1             # the platform frame
