# Tags are not part of the format.
# expect: 3:9
format: !!int 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
