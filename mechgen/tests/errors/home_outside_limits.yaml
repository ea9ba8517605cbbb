# A home outside the limits, and an active joint whose default home 0 is.
# expect: 8:68
# expect: 9:3
format: 1
name: arm
space: planar
joints:
  q1: { type: revolute, actuated: true, limits: [-2.9, 2.9], home: 3.5 }
  q4: { type: revolute, actuated: true, limits: [-3.07, -0.07] }
chains:
  c: [{ joint: q1 }, { joint: q4 }]
