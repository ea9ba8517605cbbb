# Spatial rotation forms (and `origin`) in a planar mechanism.
# expect: 11:15
# expect: 12:7
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c:
    - rotate: { rpy: [0, 0, 1] }
    - origin: { xyz: [1, 0, 0] }
    - joint: q
