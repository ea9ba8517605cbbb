# Values of the wrong shape.
# expect: 9:48
# expect: 10:46
# expect: 13:18
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true, limits: { lo: -1, hi: 1 } }
  r: { type: revolute, actuated: true, home: [0, 1] }
chains:
  c:
    - translate: 1.5
    - joint: q
    - joint: r
