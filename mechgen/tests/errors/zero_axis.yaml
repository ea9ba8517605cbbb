# An axis needs a direction.
# expect: 9:46
format: 1
name: arm
space: spatial
parameters:
  a: 1
joints:
  q: { type: revolute, actuated: true, axis: [0, 0, a - 1] }
chains:
  c: [{ joint: q }]
