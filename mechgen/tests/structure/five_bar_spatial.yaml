format: 1
name: five_bar_spatial
description: >-
  Held-out test mechanism, shaped as Gepetto's 5bar_linkage comes in: a
  planar five-bar written in spatial space with every axis along the base x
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
    - translate: [0, -0.15, 0]
    - rotate: { axis: y, angle: pi / 2 }
    - joint: mot1
    - translate: [l1, 0, 0]
    - joint: free1
    - translate: [l2, 0, 0]
    - joint: cut_a
  right:
    - translate: [0, 0.15, 0]
    - rotate: { axis: y, angle: pi / 2 }
    - joint: mot2
    - translate: [l1, 0, 0]
    - joint: free2
    - translate: [l2, 0, 0]
    - joint: cut_b
closures:
  - chains: [left, right]
end_effector: left
task: [y, z]
