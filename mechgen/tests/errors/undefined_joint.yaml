# A chain uses a joint that is not declared.
# expect: 12:14
format: 1
name: arm
space: planar
joints:
  theta1: { type: revolute, actuated: true }
  theta4: { type: revolute, actuated: true }
chains:
  c:
    - joint: theta1
    - joint: theta5
    - joint: theta4
