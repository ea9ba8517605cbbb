format: 1
name: coop_arms_contacts
description: >-
  Two planar 3R arms holding a bar through point contacts with friction (paper
  Sec. 4, H = [0 0 1]^T): a passive revolute contact joint at each hand;
  n = 8, n_p = 2, r = 3.
space: planar
parameters:
  l11: 1.2
  l12: 1.2
  l13: 0.6
  l21: 1.0
  l22: 1.0
  l23: 0.6
  half_bar: 0.5                # contact point to the object frame (bar of length 1.0)
joints:
  q11: { type: revolute, actuated: true, home: 2.5312508 }
  q12: { type: revolute, actuated: true, home: -1.7877726 }
  q13: { type: revolute, actuated: true, home: -0.7434782 }
  q21: { type: revolute, actuated: true, home: 0.7840145 }
  q22: { type: revolute, actuated: true, home: 1.4404273 }
  q23: { type: revolute, actuated: true, home: 0.9171508 }
  w1: { type: revolute, home: 0 }   # contact of arm 1
  w2: { type: revolute, home: 0 }   # contact of arm 2
chains:
  arm1:
    - translate: [-1, 0]
    - joint: q11
    - translate: [l11, 0]
    - joint: q12
    - translate: [l12, 0]
    - joint: q13
    - translate: [l13, 0]
    - joint: w1
    - translate: [half_bar, 0]   # the object frame
  arm2:
    - translate: [1, 0]
    - joint: q21
    - translate: [l21, 0]
    - joint: q22
    - translate: [l22, 0]
    - joint: q23
    - translate: [l23, 0]
    - joint: w2
    - translate: [half_bar, 0]
    - rotate: pi                 # the object frame, seen from the other end
closures:
  - chains: [arm1, arm2]
    constrain: pose
end_effector: arm1             # the held object
task: [x, y, phi]
