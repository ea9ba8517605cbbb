# The same joint twice, and the same field twice: reported, never merged.
# expect: 10:3
# expect: 13:1
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
  r: { type: revolute, actuated: true }
  q: { type: prismatic, actuated: true }
chains:
  c: [{ joint: q }, { joint: r }]
name: arm2
