# Several chains and no closure: which one is the task frame?
# expect: 3:1
format: 1
name: tree
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, actuated: true }
chains:
  left: [{ joint: a }]
  right: [{ joint: b }]
