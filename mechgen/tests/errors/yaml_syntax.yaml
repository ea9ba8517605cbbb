# A flow list that is never closed.
# expect: 7:55
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true, limits: [-1, 1 }
chains:
  c: [{ joint: q }]
