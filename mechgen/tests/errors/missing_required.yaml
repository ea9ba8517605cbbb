# No `format` and no `space`.
# expect: 3 "name"
name: arm
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
