# Gepetto's planar Delta (example-parallel-robots, robots/robot_delta), from
# its Extended URDF: three 6-D closures, `mot1_rod1` and `mot1_rod2` active.
# The import mounts it; this file adds the task, the effector's position in
# its plane of motion (the joint axes are along x).
format: 1
name: delta_gepetto
description: Gepetto's planar Delta, imported from its Extended URDF
space: spatial
imports:
  - urdf: robots/robot_delta.urdf
    tips: [eff]
    loops: robots/robot_delta.yaml
end_effector: eff
task: [y, z]
