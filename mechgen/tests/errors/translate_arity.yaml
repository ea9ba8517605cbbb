# `translate` takes [x, y] in planar space and [x, y, z] in spatial space.
# expect: 10:18
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c:
    - translate: [1, 0, 0]
    - joint: q
