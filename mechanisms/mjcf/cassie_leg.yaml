# Agility Cassie's left leg, straight from the vendored MuJoCo Menagerie model
# (cassie.xml): the import gives the chain to the foot and the two rod loops
# that close on it (the achilles rod: a ball joint and a point closure on the
# heel spring; the plantar rod: a point closure on the foot), the five motors
# as the active joints, and the floating pelvis held at its qpos0 pose. The
# shin and heel springs (stiffness 1500 and 1250 N m/rad) are locked, so that
# the leg is the rigid 5-actuator mechanism of the motors.
# Not compiled yet (mechanisms/build.rs compiles only the top folder): the
# achilles rod's spin about its own axis is an idle motion and the plantar
# loop is planar (a dependent closure row), which the dependent-row / idle-
# motion analysis of issue 23 (parts 1-2) handles.
format: 1
name: cassie_leg
description: Agility Cassie's left leg (MuJoCo Menagerie), its achilles and plantar rod loops, springs locked
space: spatial
imports:
  - mjcf: cassie.xml
    tips: [left-foot]
    lock: [left-shin, left-heel-spring]
end_effector: left_foot
