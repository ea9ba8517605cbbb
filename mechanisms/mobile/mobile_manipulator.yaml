format: 1
name: mobile_manipulator
description: Differential-drive base carrying a planar two-link arm
space: planar
parameters:
  r: 0.05
  b: 0.2
  l1: 0.4
  l2: 0.3
mobile_base:
  home: [0, 0, 0]
  wheels:
    left:  { kind: fixed, position: [0, b], radius: r }
    right: { kind: fixed, position: [0, -b], radius: r }
  tracking_point: { frame: body, position: [0.25, 0] }
joints:
  q1: { type: revolute, actuated: true, home: 0.5 }
  q2: { type: revolute, actuated: true, home: -0.8 }
chains:
  arm:
    - translate: [0.1, 0]            # the arm's shoulder on the body
    - joint: q1
    - translate: [l1, 0]
    - joint: q2
    - translate: [l2, 0]
task: [x, y]
