# mechanism_fuzz case 0x763691d3dd3dc78b: an idle motion (a locked joint) and
# the singular-home lint: the harness gave analysis::lints the home of the
# reduced mechanism (one joint fewer) with the written one, and the
# interpreter indexed past the end of the joint vector.
format: 1
name: fuzz
space: spatial
parameters:
  l1: 1
joints:
  j1: { type: prismatic, actuated: true, axis: [0.563, 0.766, 0.400], home: 0.967 }
  j2: { type: revolute, actuated: false, axis: [0.503, -0.746, 0.523], home: -1.1511791424804378 }
  j3: { type: revolute, actuated: false, limits: [-1.0, 1.5], home: 0.008303407454674111 }
  j4: { type: revolute, actuated: false, home: -0.5859805179799336 }
  j5: { type: prismatic, actuated: false, home: 0.26667269699760887 }
  j6: { type: revolute, actuated: false, home: 0.3479098453240585 }
chains:
  c1:
    - { translate: [0.949, -0.779, -1.183] }
    - { translate: [l1, 0.871, 0.105] }
    - { joint: j1 }
    - { origin: { xyz: [-1.303, -0.526, 0.152], rpy: [0, -3.094, 1.364] } }
    - { translate: [0.5447848603188714, 1.0904992519495764, -0.5256422384697904] }
    - { rotate: { rpy: [-3.100955709454221, 0.024779780009683356, -2.1180890712659397] } }
  c2:
    - { joint: j2 }
    - { translate: [0.143, -0.094, -0.917] }
  c3:
    - { translate: [-1.210, l1, 0.870] }
    - { joint: j3 }
    - { joint: j4 }
    - { origin: { xyz: [-0.601, 0.995, 0.129], rpy: [-0.126, 1.962, pi / 4] } }
    - { joint: j5 }
    - { translate: [1.139969031333201, -2.6243335432372126, 0.23324259913888395] }
    - { rotate: { rpy: [0.8819430159866207, -0.4894942206661301, -1.202446161520409] } }
  c4:
    - { joint: j6 }
closures:
  - { chains: [c4, c1], constrain: position }
  - { chains: [c2, c3], constrain: position }
end_effector: c4
task: [rx, ry, rz]
