format: 1
name: five_bar
description: >-
  Planar five-bar linkage: two active cranks at the base points A and B, two
  distal links meeting at the tool point (a position closure). Its loop is one
  RRR dyad, solved in closed form (Remark 2).
space: planar
parameters:
  l0: 1.0                      # distance between the base joints
  l1: 1.0                      # cranks
  l2: 1.0
  l3: 1.4                      # distal links
  l4: 1.4
joints:
  theta1: { type: revolute, actuated: true, limits: [1.6, 2.6], home: 2.0 }
  theta2: { type: revolute, actuated: true, limits: [0.54, 1.54], home: 1.1416 }
  theta3: { type: revolute, home: -1.143 }
  theta4: { type: revolute, home: 1.143 }
chains:
  left:
    - translate: [-l0 / 2, 0]
    - joint: theta1
    - translate: [l1, 0]
    - joint: theta3
    - translate: [l3, 0]
  right:
    - translate: [l0 / 2, 0]
    - joint: theta2
    - translate: [l2, 0]
    - joint: theta4
    - translate: [l4, 0]
closures:
  - chains: [left, right]
    constrain: position        # the two distal links are pinned at the tool point
end_effector: left
task: [x, y]
