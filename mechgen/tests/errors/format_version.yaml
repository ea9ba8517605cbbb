# A format this mechgen does not read.
# expect: 3:9
format: 2
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
