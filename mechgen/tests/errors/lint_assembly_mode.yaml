# Warning: the paper's four-bar with passive `home` values 0.3 rad off: the
# assembly polishes them back by more than the 0.05 rad a home may be off, so
# the written home is not the configuration the code uses (it might even be
# another assembly mode).
# expect: 13:35
# expect: 15:35
format: 1
name: four_bar
space: planar
parameters: { l0: 1.0, l1: 1.2, l2: 1.4, l3: 0.6, l4: 1.4 }
joints:
  theta1: { type: revolute, actuated: true, limits: [0.72, 2.27], home: 1.5 }
  theta2: { type: revolute, home: 2.1141 }
  theta3: { type: revolute, home: 5.0562 }
  theta4: { type: revolute, home: 4.4420 }
chains:
  chain1:
    - translate: [-l0 / 2, 0]
    - joint: theta1
    - translate: [l1, 0]
    - joint: theta3
    - translate: [l3 + l4, 0]
  chain2:
    - translate: [l0 / 2, 0]
    - joint: theta2
    - translate: [l2, 0]
    - joint: theta4
    - translate: [l4, 0]
closures:
  - chains: [chain1, chain2]
end_effector: chain1
task: [phi]
