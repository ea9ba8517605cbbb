# A chain passes through a coupled joint once.
# expect: 10:67
format: 1
name: arm
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, mimic: { joint: a, multiplier: -1 } }
chains:
  c: [{ joint: a }, { joint: b }, { translate: [1, 0] }, { joint: b }]
