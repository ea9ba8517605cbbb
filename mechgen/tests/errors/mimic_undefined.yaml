# The master of a coupled joint is a declared joint.
# expect: 8:63
format: 1
name: gripper
space: spatial
joints:
  left: { type: prismatic, actuated: true, axis: y }
  right: { type: prismatic, axis: [0, -1, 0], mimic: { joint: lefft } }
chains:
  l: [{ joint: left }]
  r: [{ joint: right }]
end_effector: l
