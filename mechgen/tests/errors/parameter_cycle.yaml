# Parameters defined by each other.
# expect: 7:6
format: 1
name: arm
space: planar
parameters:
  a: b + 1
  b: c / 2
  c: a
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ translate: [a, 0] }, { joint: q }]
