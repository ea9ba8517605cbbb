# A chain passes through each joint once.
# expect: 12:14
format: 1
name: arm
space: planar
joints:
  q1: { type: revolute, actuated: true }
chains:
  c:
    - joint: q1
    - translate: [1, 0]
    - joint: q1
