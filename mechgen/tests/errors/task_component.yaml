# `z` is not a component of planar space; `phy` is a misspelling.
# expect: 11:11
# expect: 11:14
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
task: [x, z, phy]
