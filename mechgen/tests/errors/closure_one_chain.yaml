# A closure joins two or more chains.
# expect: 12:13
format: 1
name: linkage
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, home: 0 }
chains:
  c1: [{ joint: a }, { joint: b }]
closures:
  - chains: [c1]
