# In planar space a revolute turns about z.
# expect: 7:46
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true, axis: x }
chains:
  c: [{ joint: q }]
