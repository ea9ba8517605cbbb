# A `mimic` names its master.
# expect: 8:31
format: 1
name: arm
space: planar
joints:
  a: { type: revolute, actuated: true }
  b: { type: revolute, mimic: { multiplier: 2 } }
chains:
  c: [{ joint: a }, { translate: [1, 0] }, { joint: b }]
