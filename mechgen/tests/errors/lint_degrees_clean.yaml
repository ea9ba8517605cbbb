# No warning: the same angles in radians, through `deg(...)`, `pi` or a
# parameter defined with them (3 * pi is more than 2π, but written in radians).
format: 1
name: arm
space: planar
parameters:
  tilt: deg(45)
  turn: 3 * pi
joints:
  q1: { type: revolute, actuated: true, limits: [-pi, pi], home: 0.5 }
  d1: { type: prismatic, actuated: true, home: 12 }
chains:
  c:
    - rotate: deg(90)
    - joint: q1
    - translate: [1.0, 0]
    - rotate: tilt
    - rotate: turn
    - joint: d1
