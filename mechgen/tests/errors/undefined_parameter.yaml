# A parameter that does not exist, with a near miss.
# expect: 12:26
format: 1
name: arm
space: planar
parameters:
  l1: 1.2
  l2: 1.4
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ translate: [l1 + l3, 0] }, { joint: q }]
