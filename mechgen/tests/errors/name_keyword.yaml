# A Rust keyword cannot be a module name; a joint name must be an identifier.
# expect: 5:7
# expect: 8:3
format: 1
name: struct
space: planar
joints:
  2q: { type: revolute, actuated: true }
chains:
  c: [{ joint: 2q }]
