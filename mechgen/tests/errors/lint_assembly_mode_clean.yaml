# No warning: the same four-bar with the home of mechanisms/four_bar.yaml,
# which assembly moves by 4e-5.
format: 1
name: four_bar
space: planar
parameters: { l0: 1.0, l1: 1.2, l2: 1.4, l3: 0.6, l4: 1.4 }
joints:
  theta1: { type: revolute, actuated: true, limits: [0.72, 2.27], home: 1.5 }
  theta2: { type: revolute, home: 1.8141 }
  theta3: { type: revolute, home: 5.0562 }
  theta4: { type: revolute, home: 4.7420 }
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
