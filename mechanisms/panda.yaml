format: 1
name: panda
description: >-
  Franka Emika Panda, a serial 7-joint arm: one chain and no closure. Joint origins
  from the franka_description URDF (translate, then rotate rpy); the end frame is
  the flange.
space: spatial
joints:
  q1: { type: revolute, actuated: true, limits: [-2.8973, 2.8973], home: 0 }
  q2: { type: revolute, actuated: true, limits: [-1.7628, 1.7628], home: -0.785 }
  q3: { type: revolute, actuated: true, limits: [-2.8973, 2.8973], home: 0 }
  q4: { type: revolute, actuated: true, limits: [-3.0718, -0.0698], home: -2.356 }
  q5: { type: revolute, actuated: true, limits: [-2.8973, 2.8973], home: 0 }
  q6: { type: revolute, actuated: true, limits: [-0.0175, 3.7525], home: 1.571 }
  q7: { type: revolute, actuated: true, limits: [-2.8973, 2.8973], home: 0.785 }
chains:
  arm:
    - origin: { xyz: [0, 0, 0.333], rpy: [0, 0, 0] }
    - joint: q1
    - origin: { xyz: [0, 0, 0], rpy: [-pi / 2, 0, 0] }
    - joint: q2
    - origin: { xyz: [0, -0.316, 0], rpy: [pi / 2, 0, 0] }
    - joint: q3
    - origin: { xyz: [0.0825, 0, 0], rpy: [pi / 2, 0, 0] }
    - joint: q4
    - origin: { xyz: [-0.0825, 0.384, 0], rpy: [-pi / 2, 0, 0] }
    - joint: q5
    - origin: { xyz: [0, 0, 0], rpy: [pi / 2, 0, 0] }
    - joint: q6
    - origin: { xyz: [0.088, 0, 0], rpy: [pi / 2, 0, 0] }
    - joint: q7
    - translate: [0, 0, 0.107]   # the flange
end_effector: arm
