# A misspelt top-level field (not reported again as missing), and one that is
# nothing like any field.
# expect: 6:1
# expect: 12:1
format: 1
spce: planar
name: arm
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
colour: red
