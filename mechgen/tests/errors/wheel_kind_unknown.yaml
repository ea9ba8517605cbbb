# An unknown wheel kind (a misspelling of `caster`).
# expect: 9:19
format: 1
name: diff
space: planar
mobile_base:
  wheels:
    left:   { kind: fixed, position: [0, 0.2], radius: 0.05 }
    back: { kind: castor, position: [-0.2, 0], offset: 0.03, radius: 0.02 }
