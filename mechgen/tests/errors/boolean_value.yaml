# Booleans are `true` and `false` only.
# expect: 7:34
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: yes, home: 0 }
chains:
  c: [{ joint: q }]
