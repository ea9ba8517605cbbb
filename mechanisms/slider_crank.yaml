format: 1
name: slider_crank
description: >-
  Planar offset slider-crank: an active crank, a connecting rod pinned to a
  passive slider on a line at height e. Its loop is one RRP dyad (circle-line
  intersection), solved in closed form (Remark 2).
space: planar
parameters:
  r: 0.4                       # crank
  l: 1.2                       # connecting rod
  e: 0.1                       # offset of the slider's line
joints:
  theta1: { type: revolute, actuated: true, home: 1.0 }
  theta2: { type: revolute, home: -1.1988 }
  s: { type: prismatic, home: 1.3927 }   # along x
chains:
  crank:
    - joint: theta1
    - translate: [r, 0]
    - joint: theta2
    - translate: [l, 0]
  slider:
    - translate: [0, e]
    - joint: s
closures:
  - chains: [crank, slider]
    constrain: position        # the rod's end is pinned to the slider
end_effector: slider
task: [x]
