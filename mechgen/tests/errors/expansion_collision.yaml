# A joint named like a part of a universal joint.
# expect: 8:3
format: 1
name: arm
space: spatial
joints:
  u: { type: universal, actuated: true }
  u_x: { type: revolute, actuated: true }
chains:
  c: [{ joint: u }, { joint: u_x }]
