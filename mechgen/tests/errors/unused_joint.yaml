# A joint declared but used in no chain.
# expect: 8:3
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
  spare: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
