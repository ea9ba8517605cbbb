# No `format` and no `space`.
# expect: 3:1
name: arm
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
