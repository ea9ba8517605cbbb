# A coupled joint with k = 0 does not move.
# expect: 8:55
format: 1
name: arm
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, mimic: { joint: a, multiplier: 0, offset: 0.5 } }
chains:
  c: [{ joint: a }, { translate: [1, 0] }, { joint: b }]
