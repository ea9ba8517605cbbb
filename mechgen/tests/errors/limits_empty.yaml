# Limits with lo >= hi.
# expect: 7:48
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true, limits: [1, -1] }
chains:
  c: [{ joint: q }]
