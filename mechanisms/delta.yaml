format: 1
name: delta
description: >-
  Delta robot (Clavel), three R-U-U legs: an active revolute at the base about
  the tangent axis, the upper arm, the forearm parallelogram modelled as a
  universal joint at each end with parallel axes, so that the platform only
  translates. Home: platform centre at (0, 0, -h) with R = I, upper arms 0.5
  rad below the horizontal, forearms in the legs' vertical planes.
space: spatial
parameters:
  rb: 0.2                      # base radius (active joints)
  rp: 0.05                     # platform radius (platform joints)
  la: 0.3                      # upper arm
  lf: 0.6                      # forearm
  t0: 0.5                      # upper-arm angle below the horizontal at home
  ex: rb + la * cos(t0) - rp   # elbow minus platform joint, radial, at home
  ez: la * sin(t0)
  beta: pi - atan2(sqrt(lf^2 - ex^2), ex)   # forearm angle at home, from the upper arm's frame
  alpha: [0, deg(120), deg(240)]
repeat:
  - for: { i: 1..3 }
    joints:
      theta{i}: { type: revolute, actuated: true, axis: [0, 1, 0], limits: [-0.5, 1.4], home: t0 }
      e{i}a: { type: revolute, axis: [0, 1, 0], home: beta - t0 }
      e{i}b: { type: revolute, axis: [0, 0, 1], home: 0 }
      p{i}b: { type: revolute, axis: [0, 0, 1], home: 0 }
      p{i}a: { type: revolute, axis: [0, 1, 0], home: -beta }
    chains:
      leg{i}:
        - rotate: { axis: z, angle: "alpha[i]" }
        - translate: [rb, 0, 0]
        - joint: theta{i}
        - translate: [la, 0, 0]
        - joint: e{i}a
        - joint: e{i}b
        - translate: [lf, 0, 0]
        - joint: p{i}b
        - joint: p{i}a
        - translate: [-rp, 0, 0]
        - rotate: { axis: z, angle: "-alpha[i]" }
closures:
  - chains: [leg1, leg2, leg3]
    constrain: pose
end_effector: leg1             # the platform frame
task: [x, y, z]
