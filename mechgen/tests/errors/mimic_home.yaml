# A coupled joint's value is k · master + c: no `home`.
# expect: 8:71
format: 1
name: gripper
space: spatial
joints:
  left: { type: prismatic, actuated: true, axis: y }
  right: { type: prismatic, axis: [0, -1, 0], mimic: { joint: left }, home: 0.01 }
chains:
  l: [{ joint: left }]
  r: [{ joint: right }]
end_effector: l
