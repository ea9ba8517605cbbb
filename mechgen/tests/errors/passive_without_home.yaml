# Passive joints need a home (it seeds the closure solver).
# expect: 9:3
# expect: 10:3
format: 1
name: linkage
space: spatial
joints:
  theta1: { type: revolute, actuated: true }
  theta2: { type: revolute }
  u: { type: universal }
chains:
  c1: [{ joint: theta1 }]
  c2: [{ joint: theta2 }, { joint: u }]
closures:
  - chains: [c1, c2]
    constrain: position
