# A universal joint has two scalar parts: the master names one of them.
# expect: 8:40
format: 1
name: wrist
space: spatial
joints:
  w: { type: universal, actuated: true }
  f: { type: revolute, mimic: { joint: w } }
chains:
  c: [{ joint: w }, { translate: [0, 0, 1] }, { joint: f }]
