# Chains that include each other.
# expect: 10:18
format: 1
name: tree
space: planar
joints:
  a: { type: revolute, actuated: true }
chains:
  b: [{ joint: a }, { include: c }]
  c: [{ include: b }]
end_effector: c
