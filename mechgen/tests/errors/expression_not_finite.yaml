# Expressions that are not finite numbers.
# expect: 7 "1 / 0"
# expect: 8 "sqrt(-1)"
# expect: 11 "acos(2)"
format: 1
name: arm
space: planar
parameters:
  a: 2 + 1 / 0
  b: sqrt(-1)
joints:
  q: { type: revolute, actuated: true }
  r: { type: revolute, home: acos(2) }
chains:
  c: [{ joint: q }, { joint: r }]
