# Expressions that are not finite numbers.
# expect: 9:10
# expect: 10:6
# expect: 13:30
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
