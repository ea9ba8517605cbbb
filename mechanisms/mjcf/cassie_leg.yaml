# Agility Cassie's left leg, straight from the vendored MuJoCo Menagerie model
# (cassie.xml): the import gives the chain to the foot and the two rod loops
# that close on it (the achilles rod: a ball joint and a point closure on the
# heel spring; the plantar rod: a point closure on the foot), and the floating
# pelvis held at its qpos0 pose. The shin and heel springs (stiffness 1500 and
# 1250 N m/rad) are locked, so that the leg is the rigid 5-actuator mechanism
# of the motors.
#
# Two choices differ from the model's defaults, both written here:
# - the active joints are the real robot's motors: the foot motor drives the
#   foot crank (the Menagerie's simplified model puts its motor on the foot
#   joint itself; with the foot as the input the plantar four-bar is near its
#   toggle at the standing pose);
# - home is the Menagerie keyframe `home` (standing), not qpos0: at qpos0 the
#   foot and the foot crank are at 0, outside their range [-140, -30] degrees.
#   The passive values are seeds that assembly polishes; the ball's three
#   angles are the keyframe's quaternion as x-y-z angles.
#
# `mechgen check` says what the analysis does with it: the plantar loop is
# planar (its out-of-plane row is dropped) and the achilles rod's spin about
# its own axis is an idle motion (one revolute of the ball is locked).
format: 1
name: cassie_leg
description: Agility Cassie's left leg (MuJoCo Menagerie), its achilles and plantar rod loops, springs locked
space: spatial
imports:
  - mjcf: cassie.xml
    tips: [left-foot]
    lock: [left-shin, left-heel-spring]
    active: [left-hip-roll, left-hip-yaw, left-hip-pitch, left-knee, left-foot-crank]
overrides:
  left_hip_roll: { home: 0.00449956 }
  left_hip_pitch: { home: 0.497301 }
  left_knee: { home: -1.1997 }
  left_foot_crank: { home: -1.52439 }
  left_achilles_rod: { home: [-0.02488, 0.04151, -0.4111] }
  left_tarsus: { home: 1.42671 }
  left_plantar_rod: { home: 1.50645 }
  left_foot: { home: -1.59681 }
end_effector: left_foot
