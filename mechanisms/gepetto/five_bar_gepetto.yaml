# Gepetto's 5-bar linkage (example-parallel-robots, robots/5bar_linkage),
# straight from its Extended URDF: the URDF cut open at `closedloop1_A`/`_B`
# and its loops file (a 6-D closure between the two frames, `mot1` and
# `mot2` active). The import mounts it (its neutral configuration does not
# close) and this file adds the task: the effector moves in the y-z plane
# (the motor axes are along x).
format: 1
name: five_bar_gepetto
description: Gepetto's 5-bar linkage, imported from its Extended URDF (a 2-DOF planar five-bar)
space: spatial
imports:
  - urdf: robots/5bar_linkage.urdf
    tips: [effector]
    loops: robots/5bar_linkage.yaml
end_effector: effector
task: [y, z]
