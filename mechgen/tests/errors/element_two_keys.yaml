# A chain element has one key; and a bare name is not an element.
# expect: 10 "joint"
# expect: 11 "q"
format: 1
name: arm
space: planar
joints:
  q: { type: revolute, actuated: true }
chains:
  c:
    - translate: [1, 0]
      joint: q
    - q
