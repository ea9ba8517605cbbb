# Several independent problems in one file, all reported, in line order.
# expect: 10:7
# expect: 14:7
# expect: 17:29
# expect: 18:35
# expect: 23:14
# expect: 27:22
# expect: 28:8
format: 1
name: FourBar
space: planar
parameters:
  l1: 1.2
  l2: sqrt(-2)
joints:
  theta1: { type: revolute, actuated: true, limits: [0.72, 2.27], home: 1.5 }
  theta2: { type: revolute, hoem: 1.8 }
  theta3: { type: revolute, axis: x, home: 5.0 }
chains:
  chain1:
    - translate: [-0.5, 0]
    - joint: theta1
    - joint: theta5
    - translate: [l1, 0]
  chain2: [{ joint: theta2 }, { joint: theta3 }]
closures:
  - chains: [chain1, chain3]
task: [z]
