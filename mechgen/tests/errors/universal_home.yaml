# The home of a universal joint is a list of 2 angles, of a spherical 3.
# expect: 8:31
# expect: 9:31
format: 1
name: arm
space: spatial
joints:
  u: { type: universal, home: 0 }
  s: { type: spherical, home: [0, 0] }
  q: { type: revolute, actuated: true }
chains:
  c1: [{ joint: q }]
  c2: [{ joint: u }, { joint: s }]
closures:
  - chains: [c1, c2]
