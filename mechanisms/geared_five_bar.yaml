format: 1
name: geared_five_bar
description: >-
  Geared five-bar linkage: the five-bar's second crank is geared to the first
  (theta2 = -theta1 + 3.1, a coupled joint), so one actuator moves the tool
  point along a coupler curve. Its loop is solved by Newton (the closed forms
  take joints of theta only).
space: planar
parameters:
  l0: 1.0                      # distance between the base joints
  l1: 1.0                      # cranks
  l2: 0.8
  l3: 1.4                      # distal links
  l4: 1.5
joints:
  theta1: { type: revolute, actuated: true, limits: [1.6, 2.4], home: 2.0 }
  theta2: { type: revolute, limits: [0.5, 1.6], mimic: { joint: theta1, multiplier: -1, offset: 3.1 } }
  theta3: { type: revolute, home: -1.1595 }
  theta4: { type: revolute, home: 1.0693 }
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
task: [x]                      # one actuator: the tool point's x (its y follows on the coupler curve)
