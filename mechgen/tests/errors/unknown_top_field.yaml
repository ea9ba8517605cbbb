# A misspelt top-level field (not reported again as missing), and one that is
# nothing like any field.
# expect: 5 "spce"
# expect: 11 "colour"
format: 1
spce: planar
name: arm
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
colour: red
