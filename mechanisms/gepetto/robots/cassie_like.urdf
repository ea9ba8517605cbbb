<!-- From Gepetto example-parallel-robots robots/cassie_like/robot.urdf (BSD-3-Clause, see LICENSE): only the kinematics kept (links, joints); visuals, collisions, inertias and meshes removed. -->
<robot name="onshape">
  <link name="pelvis">
  </link>
  <link name="hip">
  </link>
  <joint name="hip_frame" type="fixed">
    <origin xyz="2.4027501270446963816e-19 -8.0668890063688602149e-19 -8.6736173798840393239e-19" rpy="-3.141592653589793116 1.7136028460806416378e-59 8.2107331894032250249e-48" />
    <parent link="pelvis" />
    <child link="hip" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="hip_pitch">
  </link>
  <link name="hip_roll">
  </link>
  <link name="tigh">
  </link>
  <link name="shin">
  </link>
  <link name="tarsus">
  </link>
  <link name="servo_gauche">
  </link>
  <link name="half_planta_rode">
  </link>
  <link name="closedloop1_A">
  </link>
  <joint name="closedloop1_A_frame" type="fixed">
    <origin xyz="-1.2143064331837649661e-17 -5.5511151231257827021e-17 -0.17499999999999993339" rpy="-3.9998783488706165629e-16 -3.1371620499754781664e-16 -1.9299084021460934093e-16" />
    <parent link="half_planta_rode" />
    <child link="closedloop1_A" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="motor_ankle" type="revolute">
    <origin xyz="-0.059638215608785377642 -0.032907999999999826279 0.025499999999999869993" rpy="3.141592653589793116 -7.1015003008495024371e-17 0.7436019737804375751" />
    <parent link="tarsus" />
    <child link="servo_gauche" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="foot_2">
  </link>
  <link name="foot">
  </link>
  <joint name="foot_frame" type="fixed">
    <origin xyz="0.017437288551799601244 0.053494595659102195384 -5.5511151231257827021e-17" rpy="1.570796326794896558 -2.579690608625463243e-32 7.5189606883587088013e-17" />
    <parent link="foot_2" />
    <child link="foot" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="half_planta_rode_2">
  </link>
  <link name="closedloop1_B">
  </link>
  <joint name="closedloop1_B_frame" type="fixed">
    <origin xyz="-1.1102230246251565404e-16 0 -0.17499999999999993339" rpy="3.1415926535897926719 2.2472903567366436713e-16 1.9179309870310918033e-17" />
    <parent link="half_planta_rode_2" />
    <child link="closedloop1_B" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="free_ankle" type="revolute">
    <origin xyz="-0.40817321560878561115 -0.040051999999999754465 -8.3266726846886740532e-17" rpy="-4.8132115049734420068e-17 5.2714015325247162167e-17 3.0436779078917255426" />
    <parent link="tarsus" />
    <child link="foot_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="half_hachil_rode">
  </link>
  <link name="closedloop2_A">
  </link>
  <joint name="closedloop2_A_frame" type="fixed">
    <origin xyz="7.6327832942979512154e-17 2.7755575615628913511e-17 -0.25100000000000000089" rpy="-3.141592653589793116 -6.2578735636897098849e-17 -5.5511151231110433291e-17" />
    <parent link="half_hachil_rode" />
    <child link="closedloop2_A" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="free_knee" type="revolute">
    <origin xyz="0.49538451785003045913 0.066440389713804448579 -0.025000000000000022204" rpy="3.141592653589793116 7.7855609943435923412e-32 -1.57079632679489678" />
    <parent link="shin" />
    <child link="tarsus" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="motor_knee" type="revolute">
    <origin xyz="0.11999999999999999556 0 0" rpy="3.141592653589793116 -1.2509380223995319123e-32 0.89341897777118783885" />
    <parent link="tigh" />
    <child link="shin" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="half_hachil_rode_2">
  </link>
  <link name="closedloop2_B">
  </link>
  <joint name="closedloop2_B_frame" type="fixed">
    <origin xyz="0 0 -0.25100000000000000089" rpy="0 -0 -5.8367148812184334304e-33" />
    <parent link="half_hachil_rode_2" />
    <child link="closedloop2_B" />
    <axis xyz="0 0 0" />
  </joint>
  <joint name="motor_tigh" type="revolute">
    <origin xyz="-0.024999999999999994449 -6.9388939039072283776e-18 -0.069698146467463528708" rpy="1.9890235727123534246e-47 1.5707963267948961139 0" />
    <parent link="hip_roll" />
    <child link="tigh" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="motor_hip2" type="revolute">
    <origin xyz="-0.019115999999999976761 4.5009618254709948815e-10 -0.037728323691212151125" rpy="-1.5707963267948961139 -8.3200173597528512219e-32 -1.570796326794896336" />
    <parent link="hip_pitch" />
    <child link="hip_roll" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="motor_hip1" type="revolute">
    <origin xyz="-0.019710351940020659489 -0.13804195854893208661 0.025308433594891127649" rpy="-3.141592653589793116 -1.570796326794896558 0" />
    <parent link="pelvis" />
    <child link="hip_pitch" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="servo_gauche_int1_1">
  </link>
  <link name="servo_gauche_int2_1">
  </link>
  <joint name="servo_gauche_half_planta_rode_rev0" type="revolute">
    <origin xyz="-3.3306690738754696213e-16 0.061228364595627748912 0.0063374999999999820366" />
    <parent link="servo_gauche" />
    <child link="servo_gauche_int1_1" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="servo_gauche_half_planta_rode_rev1" type="revolute">
    <parent link="servo_gauche_int1_1" />
    <child link="servo_gauche_int2_1" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="servo_gauche_half_planta_rode_rev2" type="revolute">
    <parent link="servo_gauche_int2_1" />
    <child link="half_planta_rode" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
  <link name="foot_2_int1_2">
  </link>
  <link name="foot_2_int2_2">
  </link>
  <joint name="foot_2_half_planta_rode_2_rev0" type="revolute">
    <origin xyz="-0.044721183654949425712 0.032465595659102119974 0.0047499999999999764633" />
    <parent link="foot_2" />
    <child link="foot_2_int1_2" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="foot_2_half_planta_rode_2_rev1" type="revolute">
    <parent link="foot_2_int1_2" />
    <child link="foot_2_int2_2" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="foot_2_half_planta_rode_2_rev2" type="revolute">
    <parent link="foot_2_int2_2" />
    <child link="half_planta_rode_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
  <link name="tarsus_int1_3">
  </link>
  <link name="tarsus_int2_3">
  </link>
  <joint name="tarsus_half_hachil_rode_rev0" type="revolute">
    <origin xyz="0.12533558857838403289 0.020589067772979641191 0" />
    <parent link="tarsus" />
    <child link="tarsus_int1_3" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tarsus_half_hachil_rode_rev1" type="revolute">
    <parent link="tarsus_int1_3" />
    <child link="tarsus_int2_3" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tarsus_half_hachil_rode_rev2" type="revolute">
    <parent link="tarsus_int2_3" />
    <child link="half_hachil_rode" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
  <link name="tigh_int1_4">
  </link>
  <link name="tigh_int2_4">
  </link>
  <joint name="tigh_half_hachil_rode_2_rev0" type="revolute">
    <origin xyz="0 0 0.071140999999999968151" />
    <parent link="tigh" />
    <child link="tigh_int1_4" />
    <axis xyz="1 0 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tigh_half_hachil_rode_2_rev1" type="revolute">
    <parent link="tigh_int1_4" />
    <child link="tigh_int2_4" />
    <axis xyz="0 1 0" />
    <limit effort="1" velocity="20" />
  </joint>
  <joint name="tigh_half_hachil_rode_2_rev2" type="revolute">
    <parent link="tigh_int2_4" />
    <child link="half_hachil_rode_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
  </joint>
</robot>
