format: 1
name: four_bar                 # snake_case; becomes the generated Rust module name
description: Planar four-bar linkage, one active crank (paper Sec. 3.2)
space: planar                  # planar | spatial
parameters:                    # named constants, in metres and radians
  l0: 1.0
  l1: 1.2
  l2: 1.4
  l3: 0.6
  l4: 1.4
joints:                        # declaration order is the order of the joint vector
  theta1: { type: revolute, actuated: true, limits: [0.72, 2.27], home: 1.5 }
  theta2: { type: revolute, home: 1.8141 }   # actuated: false (passive) is the default
  theta3: { type: revolute, home: 5.0562 }
  theta4: { type: revolute, home: 4.7420 }
chains:                        # each chain: from the base frame to its end frame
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
  - chains: [chain1, chain2]   # the end frames of these chains coincide
    constrain: pose            # pose (default) | position
end_effector: chain1           # the task frame is this chain's end frame
task: [phi]                    # the controlled components of the task-frame posture
