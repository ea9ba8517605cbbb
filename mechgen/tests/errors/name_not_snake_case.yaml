# The name becomes a Rust module.
# expect: 4:7
format: 1
name: FourBar
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c: [{ joint: q }]
