# Warning: one length in millimetres among lengths in metres (a factor of
# more than 100 between the longest and the shortest translation); the odd
# one, farthest from the others, is reported.
# expect: 18:18
format: 1
name: arm
space: spatial
parameters:
  upper: 0.45
joints:
  q1: { type: revolute, actuated: true, home: 0.1 }
  q2: { type: revolute, actuated: true, axis: y, home: 0.2 }
  q3: { type: revolute, actuated: true, axis: y, home: 0.3 }
chains:
  arm:
    - translate: [0, 0, 0.3]
    - joint: q1
    - translate: [0, 0, 120]
    - joint: q2
    - translate: [upper, 0, 0]
    - joint: q3
    - origin: { xyz: [0.25, 0, 0.05], rpy: [0, 0, 0] }
