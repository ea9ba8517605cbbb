# A chain of `mimic`s ends at a joint of θ: a cycle is reported at each of its joints.
# expect: 8:40
# expect: 9:40
format: 1
name: fingers
space: planar
joints:
  a: { type: revolute, mimic: { joint: b, multiplier: 2 } }
  b: { type: revolute, mimic: { joint: a } }
  c: { type: revolute, actuated: true }
chains:
  one: [{ joint: c }, { translate: [1, 0] }, { joint: a }]
  two: [{ joint: c }, { translate: [1, 0] }, { joint: b }]
end_effector: one
