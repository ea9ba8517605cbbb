# A closure names each chain once.
# expect: 13:22
format: 1
name: linkage
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, home: 0 }
chains:
  c1: [{ joint: a }]
  c2: [{ joint: b }]
closures:
  - chains: [c1, c2, c1]
