# Parameters refer to the ones above them.
# expect: 7:11
format: 1
name: arm
space: planar
parameters:
  l1: 2 * l2
  l2: 1.4
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ translate: [l1, 0] }, { joint: q }]
