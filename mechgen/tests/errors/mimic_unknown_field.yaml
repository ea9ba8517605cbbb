# The fields of `mimic` are `joint`, `multiplier` and `offset`.
# expect: 8:43
format: 1
name: arm
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, mimic: { joint: a, multipler: -1 } }
chains:
  c: [{ joint: a }, { translate: [1, 0] }, { joint: b }]
