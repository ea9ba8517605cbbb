# One mechanism per file.
# expect: 10:1
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
---
format: 1
