<?xml version="1.0"?>
<!-- A planar four-bar written for mechgen's tests in the onshape-to-robot
     convention (frames `closing_<name>_1`/`_2`, each a link carried by a fixed
     joint named `<frame>_frame`, as onshape-to-robot exports its frames). Written
     by hand for this repository (no third-party content). The cut is at the
     coupler-rocker pin: at the neutral configuration the two frames are 0.15 m
     apart, so the import mounts it. -->
<robot name="four_bar_closing">
  <link name="base"/>
  <link name="crank_link"/>
  <link name="coupler_link"/>
  <link name="rocker_link"/>
  <link name="tool"/>
  <link name="closing_pin_1"/>
  <link name="closing_pin_2"/>
  <joint name="crank" type="revolute">
    <parent link="base"/>
    <child link="crank_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="coupler" type="revolute">
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <parent link="crank_link"/>
    <child link="coupler_link"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_frame" type="fixed">
    <origin xyz="0.25 0.1 0" rpy="0 0 0"/>
    <parent link="coupler_link"/>
    <child link="tool"/>
  </joint>
  <joint name="closing_pin_1_frame" type="fixed">
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <parent link="coupler_link"/>
    <child link="closing_pin_1"/>
  </joint>
  <joint name="rocker" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="rocker_link"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="closing_pin_2_frame" type="fixed">
    <origin xyz="0.45 0 0" rpy="0 0 1.5707963267948966"/>
    <parent link="rocker_link"/>
    <child link="closing_pin_2"/>
  </joint>
</robot>
