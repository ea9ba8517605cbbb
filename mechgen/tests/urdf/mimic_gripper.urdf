<?xml version="1.0"?>
<!-- A wrist and a gripper for the tests of `<mimic>` import (written for them). -->
<robot name="MimicGripper">
  <link name="base"/>
  <link name="palm"/>
  <link name="left"/>
  <link name="right"/>
  <link name="camera"/>
  <link name="drive_wheel"/>
  <link name="knuckle"/>
  <joint name="wrist" type="revolute">
    <parent link="base"/><child link="palm"/>
    <origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1"/>
  </joint>
  <joint name="left_slide" type="prismatic">
    <parent link="palm"/><child link="left"/>
    <origin xyz="0 0.01 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04"/>
  </joint>
  <joint name="right_slide" type="prismatic">
    <parent link="palm"/><child link="right"/>
    <origin xyz="0 -0.01 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0.01"/>
    <mimic joint="left_slide" multiplier="-1" offset="0.01"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="right"/><child link="camera"/>
    <origin xyz="0 0 0.03"/>
    <mimic joint="left_slide"/>
  </joint>
  <joint name="drive" type="continuous">
    <parent link="base"/><child link="drive_wheel"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="knuckle_joint" type="revolute">
    <parent link="palm"/><child link="knuckle"/>
    <origin xyz="0.02 0 0.04"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2"/>
    <mimic joint="drive" multiplier="0.5" offset="-0.2"/>
  </joint>
</robot>
