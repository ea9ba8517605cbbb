# Gepetto's Cassie-like leg (example-parallel-robots, robots/cassie_like),
# from its Extended URDF: the plantar and achilles rods cut in their middle
# (two 6-D closures), each half on a ball joint (three revolutes), five
# motors active. The import mounts it; the task is the foot's pose.
format: 1
name: cassie_gepetto
description: Gepetto's Cassie-like leg, imported from its Extended URDF
space: spatial
imports:
  - urdf: robots/cassie_like.urdf
    tips: [foot]
    loops: robots/cassie_like.yaml
end_effector: foot
