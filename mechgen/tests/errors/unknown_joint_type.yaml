# A misspelt joint type, and a joint without one.
# expect: 8:14
# expect: 9:3
format: 1
name: arm
space: planar
joints:
  q: { type: revolut, actuated: true }
  r: { actuated: true }
chains:
  c: [{ joint: q }, { joint: r }]
