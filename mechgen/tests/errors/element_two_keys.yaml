# A chain element has one key; and a bare name is not an element.
# expect: 12:7
# expect: 13:7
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
