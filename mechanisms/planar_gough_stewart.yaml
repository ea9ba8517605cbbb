format: 1
name: planar_gough_stewart
description: >-
  Planar Gough-Stewart platform, 3-RPR (paper Sec. 3.3): three legs, each a passive
  base revolute, an active prismatic joint along the leg and a passive platform
  revolute; geometry and home as fixed in paper-mechanisms.md.
space: planar
parameters:
  rb: 2.0                      # radius of the base joints B_i
  l: 0.5                       # radius of the platform attachment points A_i
  b1: deg(90)                  # angles of B_i
  b2: deg(210)
  b3: deg(330)
  g1: deg(30)                  # angles gamma_i of A_i in the platform frame
  g2: deg(150)
  g3: deg(270)
  # leg vectors A_i - B_i at home (platform at (0, 0), phi = 0)
  dx1: l * cos(g1) - rb * cos(b1)
  dy1: l * sin(g1) - rb * sin(b1)
  dx2: l * cos(g2) - rb * cos(b2)
  dy2: l * sin(g2) - rb * sin(b2)
  dx3: l * cos(g3) - rb * cos(b3)
  dy3: l * sin(g3) - rb * sin(b3)
joints:
  theta1: { type: revolute, home: "atan2(dy1, dx1)" }
  d2: { type: prismatic, actuated: true, home: "sqrt(dx1^2 + dy1^2)" }
  theta3: { type: revolute, home: "g1 + pi - atan2(dy1, dx1)" }
  theta4: { type: revolute, home: "atan2(dy2, dx2)" }
  d5: { type: prismatic, actuated: true, home: "sqrt(dx2^2 + dy2^2)" }
  theta6: { type: revolute, home: "g2 + pi - atan2(dy2, dx2)" }
  theta7: { type: revolute, home: "atan2(dy3, dx3)" }
  d8: { type: prismatic, actuated: true, home: "sqrt(dx3^2 + dy3^2)" }
  theta9: { type: revolute, home: "g3 + pi - atan2(dy3, dx3)" }
chains:
  leg1:
    - translate: [rb * cos(b1), rb * sin(b1)]
    - joint: theta1
    - joint: d2
    - joint: theta3
    - translate: [l, 0]
    - rotate: pi - g1
  leg2:
    - translate: [rb * cos(b2), rb * sin(b2)]
    - joint: theta4
    - joint: d5
    - joint: theta6
    - translate: [l, 0]
    - rotate: pi - g2
  leg3:
    - translate: [rb * cos(b3), rb * sin(b3)]
    - joint: theta7
    - joint: d8
    - joint: theta9
    - translate: [l, 0]
    - rotate: pi - g3
closures:
  - chains: [leg1, leg2, leg3]
    constrain: pose
end_effector: leg1             # the platform frame
task: [x, y, phi]
