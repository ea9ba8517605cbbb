format: 1
name: spherical_5r
description: >-
  Held-out test mechanism: a spherical five-bar. Every revolute axis passes
  through the origin (only rotations between the joints); two actuated
  cranks; cut at the fifth revolute, whose place the point closure at the
  unit sphere takes (two links that share the centre and a point turn about
  the line through both). Written with 3 position rows, of which the radial
  one is dependent: r = 2, n_e = 2.
space: spatial
joints:
  a1: { type: revolute, actuated: true, home: 0.3 }
  a2: { type: revolute, home: 1.05820647 }
  b1: { type: revolute, actuated: true, home: 2.0 }
  b2: { type: revolute, home: -2.28608251 }
chains:
  left:
    - joint: a1
    - rotate: { axis: x, angle: 0.7 }
    - joint: a2
    - rotate: { axis: x, angle: 0.9 }
    - translate: [0, 0, 1]
  right:
    - rotate: { axis: y, angle: 0.9 }
    - joint: b1
    - rotate: { axis: x, angle: 0.8 }
    - joint: b2
    - rotate: { axis: x, angle: 0.85 }
    - translate: [0, 0, 1]
closures:
  - chains: [left, right]
    constrain: position
end_effector: left
task: [x, y]
