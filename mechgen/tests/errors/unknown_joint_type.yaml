# A misspelt joint type, and a joint without one.
# expect: 7 "revolut"
# expect: 8 "r"
format: 1
name: arm
space: planar
joints:
  q: { type: revolut, actuated: true }
  r: { actuated: true }
chains:
  c: [{ joint: q }, { joint: r }]
