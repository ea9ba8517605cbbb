# Warning: angles that look like degrees (|value| > 2π with neither `pi` nor
# `deg`): a planar `rotate`, a parameter used as a `rotate` angle, a revolute
# `home` and both of its `limits`. The prismatic `home` is a length.
# expect: 13:9
# expect: 15:50
# expect: 15:56
# expect: 15:68
# expect: 19:15
format: 1
name: arm
space: planar
parameters:
  tilt: 45
joints:
  q1: { type: revolute, actuated: true, limits: [-170, 170], home: 30 }
  d1: { type: prismatic, actuated: true, home: 12 }
chains:
  c:
    - rotate: 90
    - joint: q1
    - translate: [1.0, 0]
    - rotate: tilt
    - joint: d1
