format: 1
name: broken
space: planar
joints:
  theta1: { type: revolute, actuated: true, axsi: z, home: 0 }
chains:
  arm:
    - joint: theta1
    - translate: [1, 0]
