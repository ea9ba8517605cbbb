# Expressions that do not parse; the column points inside the (quoted) scalar.
# expect: 9:13
# expect: 13:22
# expect: 14:21
format: 1
name: arm
space: planar
parameters:
  l1: 1.2 * * 2
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ translate: ["(l1 + 1", 0] }, { joint: q }]
  d: [{ translate: [sine(1), 0] }]
end_effector: c
