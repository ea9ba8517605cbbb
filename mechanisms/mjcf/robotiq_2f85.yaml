# The Robotiq 2F-85 gripper, straight from the vendored MuJoCo Menagerie model
# (2f85.xml): two four-bars (driver, coupler, spring link, follower per side,
# closed by `connect` at the follower), the tendon actuator driving the right
# driver, and the left driver coupled to it by the model's
# `<equality><joint polycoef="0 1 0 0 0">` (a mimic joint).
# Not compiled yet: it needs the `mimic` joints (issue 23 part 3) and the
# dependent rows of its planar loops (part 1).
format: 1
name: robotiq_2f85
description: Robotiq 2F-85 (MuJoCo Menagerie), both four-bars closed, the second driver coupled to the first
space: spatial
imports:
  - mjcf: 2f85.xml
    tips: [right_pad, left_pad]
end_effector: right_pad
