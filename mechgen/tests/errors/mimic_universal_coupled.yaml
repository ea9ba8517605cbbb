# Only a revolute or prismatic joint is coupled.
# expect: 8:25
format: 1
name: wrist
space: spatial
joints:
  a: { type: revolute, actuated: true }
  w: { type: universal, mimic: { joint: a } }
chains:
  c: [{ joint: a }, { translate: [0, 0, 1] }, { joint: w }]
