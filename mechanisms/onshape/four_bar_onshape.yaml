# A four-bar exported as onshape-to-robot does (four_bar_closing.urdf: a URDF
# tree with the frames `closing_pin_1` and `closing_pin_2` where the loop was
# cut): the import turns the frame pair into a point closure. The URDF says
# nothing of actuation, so the import writes every joint active; here the
# coupler and the rocker are made passive. Its axes are along z: a planar loop
# in spatial space, whose point closure keeps 2 rows.
format: 1
name: four_bar_onshape
description: A four-bar with onshape-to-robot closing frames, the crank driven
space: spatial
imports:
  - urdf: four_bar_closing.urdf
    tips: [tool]
overrides:
  coupler: { actuated: false }
  rocker: { actuated: false }
end_effector: tool
task: [x]
