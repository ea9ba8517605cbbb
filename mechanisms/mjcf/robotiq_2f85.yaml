# The Robotiq 2F-85 gripper, straight from the vendored MuJoCo Menagerie model
# (2f85.xml): two four-bars (driver, coupler, spring link, follower per side,
# closed by `connect` at the follower), the tendon actuator driving the right
# driver, and the left driver coupled to it by the model's
# `<equality><joint polycoef="0 1 0 0 0">` (a mimic joint).
#
# The 2F-85 is an adaptive gripper: each finger's loop (driver, coupler,
# follower, spring link and the pin at the follower: five revolutes of a
# planar loop, two rows) moves in two ways per side, and only the driver is
# actuated. Until a pad touches an object, the spring link's spring holds the
# coupler against its stop at 0 (its range is [-1.57, 0]); that is the
# mechanism written here, with the two couplers locked at qpos0 = 0. Without
# the lock, `mechgen check` refuses the file as under-actuated and names the
# joints of the free motion.
format: 1
name: robotiq_2f85
description: Robotiq 2F-85 (MuJoCo Menagerie) in free motion, both four-bars closed, the second driver coupled to the first
space: spatial
imports:
  - mjcf: 2f85.xml
    tips: [right_pad, left_pad]
    lock: [right_coupler_joint, left_coupler_joint]
end_effector: right_pad
task: [x]                      # the right pad's opening
