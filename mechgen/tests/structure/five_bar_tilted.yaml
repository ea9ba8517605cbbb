format: 1
name: five_bar_tilted
description: >-
  Held-out test mechanism, shaped as Gepetto's 5bar_linkage comes in: a
  planar five-bar written in spatial space with every axis along a tilted direction (not a base axis)
  axis, cut at a revolute on each side (cut_a, cut_b: coaxial at the cut)
  with a 6-D pose closure. Three of its six rows are dependent (the loop is
  planar) and the coaxial pair turns together (an idle motion): a 2-DOF
  five-bar.
space: spatial
parameters:
  l1: 0.2
  l2: 0.3
joints:
  mot1: { type: revolute, actuated: true, home: 0.5 }
  free1: { type: revolute, home: -0.3187 }
  cut_a: { type: revolute, home: 0 }
  mot2: { type: revolute, actuated: true, home: -0.5 }
  free2: { type: revolute, home: 0.3187 }
  cut_b: { type: revolute, home: 0.3626 }
chains:
  left:
    - rotate: { rpy: [0.3, 0.5, 0.2] }
    - translate: [0, -0.15, 0]
    - joint: mot1
    - translate: [l1, 0, 0]
    - joint: free1
    - translate: [l2, 0, 0]
    - joint: cut_a
  right:
    - rotate: { rpy: [0.3, 0.5, 0.2] }
    - translate: [0, 0.15, 0]
    - joint: mot2
    - translate: [l1, 0, 0]
    - joint: free2
    - translate: [l2, 0, 0]
    - joint: cut_b
closures:
  - chains: [left, right]
end_effector: left
task: [x, y]
