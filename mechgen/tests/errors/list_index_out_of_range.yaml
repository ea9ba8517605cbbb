# `b[i]` counts from 1 and stops at the list's length.
# expect: 14:26
format: 1
name: legs
space: planar
parameters:
  b: [1.0, 2.0, 3.0]
repeat:
  - for: { i: 1..3 }
    joints:
      j{i}: { type: revolute, actuated: true }
    chains:
      leg{i}:
        - translate: ["b[i + 1]", 0]
        - joint: j{i}
end_effector: leg1
