# No warning: lengths from 1.2 m down to 35 mm (a factor of 34), and a zero
# translation, which is not a length.
format: 1
name: arm
space: planar
joints:
  q1: { type: revolute, actuated: true, home: 0.1 }
  q2: { type: revolute, actuated: true, home: 0.2 }
chains:
  arm:
    - translate: [0, 0]
    - joint: q1
    - translate: [1.2, 0]
    - joint: q2
    - translate: [0.035, 0]
