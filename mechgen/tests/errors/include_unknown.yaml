# `include` of a chain that does not exist.
# expect: 11:16
format: 1
name: tree
space: planar
joints:
  a: { type: revolute, actuated: true }
chains:
  base: [{ joint: a }]
  tip:
    - include: bse
    - translate: [1, 0]
end_effector: tip
