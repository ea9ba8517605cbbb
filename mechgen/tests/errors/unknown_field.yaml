# A misspelt field of a joint.
# expect: 12:29
format: 1
name: four_bar
space: planar
parameters:
  l0: 1.0
  l1: 1.2
  l2: 1.4
  l3: 0.6
joints:
  theta1: { type: revolute, axsi: z, actuated: true, home: 1.5 }
  theta2: { type: revolute, home: 1.8 }
chains:
  chain1:
    - translate: [-l0 / 2, 0]
    - joint: theta1
    - translate: [l1, 0]
  chain2:
    - translate: [l0 / 2, 0]
    - joint: theta2
    - translate: [l2, 0]
closures:
  - chains: [chain1, chain2]
    constrain: position
