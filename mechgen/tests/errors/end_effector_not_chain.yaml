# The end-effector is a chain.
# expect: 15:15
format: 1
name: linkage
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, home: 0 }
chains:
  chain1: [{ joint: a }]
  chain2: [{ joint: b }]
closures:
  - chains: [chain1, chain2]
    constrain: position
end_effector: chian2
