# `z` is not a component of planar space; `phy` is a misspelling.
# expect: 10 "z"
# expect: 10 "phy"
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
task: [x, z, phy]
