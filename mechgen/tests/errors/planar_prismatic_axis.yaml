# In planar space a prismatic joint slides in the xy-plane.
# expect: 7:47
format: 1
name: arm
space: planar
joints:
  d: { type: prismatic, actuated: true, axis: [1, 0, 1] }
chains:
  c: [{ joint: d }]
