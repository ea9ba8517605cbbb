# List parameters cannot be runtime parameters.
# expect: 7:15
format: 1
name: arm
space: planar
parameters:
  b: { value: [1, 2], runtime: true }
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
