<?xml version="1.0"?>
<!-- A small test robot: a revolute joint with a name that is not an identifier,
     a continuous joint, a prismatic joint, a fixed tool frame and a floating
     joint off the path. -->
<robot name="TestBot">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="tool"/>
  <link name="drone"/>
  <joint name="shoulder-pitch" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.4 0 0" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.3 0 0"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="l3"/>
    <child link="tool"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="free" type="floating">
    <parent link="base"/>
    <child link="drone"/>
  </joint>
</robot>
