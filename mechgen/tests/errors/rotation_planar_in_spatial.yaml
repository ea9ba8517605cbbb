# The planar `rotate: angle` in a spatial mechanism.
# expect: 10:15
format: 1
name: arm
space: spatial
joints:
  q: { type: revolute, actuated: true }
chains:
  c:
    - rotate: pi / 2
    - joint: q
