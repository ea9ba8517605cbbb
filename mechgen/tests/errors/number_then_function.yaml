# A number written against a name: a function is called on the number
# (`deg(60)`, which the reader accepts), a parameter is multiplied (`2 * l1`).
# expect: 10:9
# expect: 15:19
format: 1
name: arm
space: planar
parameters:
  l1: 1.0
  tilt: 60deg
joints:
  q1: { type: revolute, actuated: true }
chains:
  c:
    - translate: [2l1, 0]
    - joint: q1
    - rotate: tilt
