format: 1
name: rssr_ball_ball
description: >-
  Held-out test mechanism: the RSSR linkage of generated-tests with a real
  ball at B (`type: spherical`, three revolutes) and the position closure
  at C: the coupler between the two spherical pairs spins about its own
  axis, an idle motion that prepare removes by locking one revolute of the
  ball (the ball becomes a universal joint).
space: spatial
parameters:
  r1: 0.4
  r2: 0.7
  l: 1.3
  dx: 0.3
  dy: 0.2
  dz: 1.2
joints:
  t1: { type: revolute, actuated: true, home: 0.5 }
  u: { type: spherical, home: [0.48, -0.29, 0] }
  t2: { type: revolute, home: 4.85 }
chains:
  input:
    - joint: t1
    - translate: [r1, 0, 0]
    - joint: u
    - translate: [0, 0, l]
  output:
    - translate: [dx, dy, dz]
    - rotate: { rpy: [0, pi / 2, 0] }
    - joint: t2
    - translate: [r2, 0, 0]
closures:
  - chains: [input, output]
    constrain: position
end_effector: output
task: [y]
