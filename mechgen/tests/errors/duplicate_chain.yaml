# A chain made by `repeat` that has the name of a top-level chain.
# expect: 15:7
format: 1
name: legs
space: planar
joints:
  a: { type: revolute, actuated: true }
chains:
  leg2: [{ joint: a }]
repeat:
  - for: { i: 1..3 }
    joints:
      j{i}: { type: revolute, actuated: true }
    chains:
      leg{i}:
        - joint: j{i}
end_effector: leg1
