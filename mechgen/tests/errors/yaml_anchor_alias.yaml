# Anchors and aliases are not part of the format.
# expect: 8:15
# expect: 9:15
format: 1
name: arm
space: planar
joints:
  q1: { type: &rev revolute, actuated: true }
  q2: { type: *rev, actuated: true }
chains:
  c: [{ joint: q1 }, { joint: q2 }]
