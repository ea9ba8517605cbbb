# `z_along` needs a direction.
# expect: 10:26
format: 1
name: arm
space: spatial
joints:
  q: { type: revolute, actuated: true }
chains:
  c:
    - rotate: { z_along: [0, 0, 0] }
    - joint: q
