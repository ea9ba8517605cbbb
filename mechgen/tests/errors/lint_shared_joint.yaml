# Warning: joint `q1` is in both chains, but the chains differ before it
# (a common prefix would be the same elements up to the joint).
# expect: 19:16
format: 1
name: two_arms
space: planar
joints:
  q1: { type: revolute, actuated: true, home: 0.1 }
  q2: { type: revolute, actuated: true, home: 0.2 }
  q3: { type: revolute, actuated: true, home: 0.3 }
chains:
  left:
    - { translate: [-1, 0] }
    - { joint: q1 }
    - { translate: [1, 0] }
    - { joint: q2 }
  right:
    - { translate: [1, 0] }
    - { joint: q1 }
    - { translate: [1, 0] }
    - { joint: q3 }
end_effector: left
