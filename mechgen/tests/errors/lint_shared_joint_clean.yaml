# No warning: a shared joint in a common prefix, written out in `middle` and
# through `include` in `right`.
format: 1
name: tree
space: planar
joints:
  q1: { type: revolute, actuated: true, home: 0.1 }
  q2: { type: revolute, actuated: true, home: 0.2 }
  q3: { type: revolute, actuated: true, home: 0.3 }
  q4: { type: revolute, actuated: true, home: 0.4 }
chains:
  left:
    - { translate: [-1, 0] }
    - { joint: q1 }
    - { translate: [1, 0] }
    - { joint: q2 }
  middle:
    - { translate: [-1, 0] }
    - { joint: q1 }
    - { translate: [0, 1] }
    - { joint: q3 }
  right:
    - { include: left }
    - { translate: [1, 0] }
    - { joint: q4 }
end_effector: left
