# Names in a repeat block carry its variable; `{j}` is not it.
# expect: 10:7
# expect: 13:7
format: 1
name: legs
space: planar
repeat:
  - for: { i: [1, 2] }
    joints:
      base: { type: revolute, actuated: true }
      j{i}: { type: revolute, actuated: true }
    chains:
      j{j}:
        - joint: base
        - joint: j{i}
