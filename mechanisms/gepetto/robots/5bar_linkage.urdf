<!-- From Gepetto example-parallel-robots robots/5bar_linkage/robot.urdf (BSD-3-Clause, see LICENSE): only the kinematics kept (links, joints); visuals, collisions, inertias and meshes removed. -->
<robot name="onshape">
  <link name="built">
  </link>
  <link name="rod">
  </link>
  <link name="rod_2">
  </link>
  <link name="sphere">
  </link>
  <joint name="closedloop1_A" type="revolute">
    <origin xyz="2.7755575615628913511e-17 -0.46000000000000001998 -2.7755575615628913511e-17" rpy="2.0436181652775820801e-30 6.9767163393490848699e-30 1.570796326794896558" />
    <parent link="rod_2" />
    <child link="sphere" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free1" type="revolute">
    <origin xyz="2.7755575615628913511e-17 -0.45999999999999990896 0.050000000000000016653" rpy="-1.5128280870939263564e-40 -3.6734198463195946286e-40 -6.1876044703704446752e-78" />
    <parent link="rod" />
    <child link="rod_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="mot1" type="revolute">
    <origin xyz="0.10000000000000000555 0.14999999999999996669 0.042018709005587850935" rpy="1.570796326794896558 -0 1.570796326794896558" />
    <parent link="built" />
    <child link="rod" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="rod_3">
  </link>
  <link name="end_rod">
  </link>
  <link name="effector">
  </link>
  <joint name="effector_frame" type="fixed">
    <origin xyz="0 -0.52750000000000019096 1.3877787807814456755e-17" rpy="-1.5707963267948958919 -1.570796326794896558 0" />
    <parent link="end_rod" />
    <child link="effector" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="sphere_2">
  </link>
  <joint name="closedloop1_B" type="revolute">
    <origin xyz="-5.5511151231257827021e-17 -0.45999999999999985345 0.050000000000000002776" rpy="-6.1152609076707444674e-30 1.2212640759497854267e-29 -2.9143354396410176762e-16" />
    <parent link="end_rod" />
    <child link="sphere_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free2" type="revolute">
    <origin xyz="2.7755575615628913511e-17 0.45999999999999996447 0" rpy="3.7235323964476006137e-42 7.1746481373430608542e-42 -3.141592653589793116" />
    <parent link="rod_3" />
    <child link="end_rod" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="mot2" type="revolute">
    <origin xyz="0.10000000000000001943 -0.15000000000000007772 0.042018709005587989713" rpy="-1.570796326794896558 -2.2204460492503120948e-16 -1.570796326794896558" />
    <parent link="built" />
    <child link="rod_3" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
</robot>
