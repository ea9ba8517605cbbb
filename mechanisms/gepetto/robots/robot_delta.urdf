<!-- From Gepetto example-parallel-robots robots/robot_delta/robot.urdf (BSD-3-Clause, see LICENSE): only the kinematics kept (links, joints); visuals, collisions, inertias and meshes removed. -->
<robot name="onshape">
  <link name="built">
  </link>
  <link name="rod1">
  </link>
  <link name="connecting_rod1">
  </link>
  <link name="effector">
  </link>
  <link name="eff">
  </link>
  <joint name="eff_frame" type="fixed">
    <origin xyz="-0.0050000000000000131145 0.012000000000000017597 -0.0025000000000000004857" rpy="-1.570796326794896558 1.570796326794896558 0" />
    <parent link="effector" />
    <child link="eff" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="sphere">
  </link>
  <joint name="closedloop3_B" type="revolute">
    <origin xyz="-0.0096592582628906940162 -0.0025881904510252004559 -0.0074999999999999997224" rpy="3.141592653589793116 3.469446951952502881e-16 -0.021170584225393276195" />
    <parent link="effector" />
    <child link="sphere" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="sphere_2">
  </link>
  <joint name="closedloop2_B" type="revolute">
    <origin xyz="-1.7347234759768070944e-18 6.9388939039072283776e-18 -0.0024999999999999996184" rpy="-3.141592653589793116 1.1122345866076180164e-28 3.1204220693644000306" />
    <parent link="effector" />
    <child link="sphere_2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free2_rod1" type="revolute">
    <origin xyz="0 -0.059999999999999983902 0" rpy="-3.141592653589793116 7.0113230956924185612e-27 1.704204991525385563e-18" />
    <parent link="connecting_rod1" />
    <child link="effector" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" lower="-1.570796326794896558" upper="1.570796326794896558" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free1_rod1" type="revolute">
    <origin xyz="-1.7347234759768070944e-18 0.040000000000000007772 0" rpy="3.141592653589793116 -5.7397185098697670323e-42 -7.0922928823064416586e-19" />
    <parent link="rod1" />
    <child link="connecting_rod1" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="mot1_rod1" type="revolute">
    <origin xyz="0.0050000000000004901635 -0.0099999999999999776568 0.049999999999999863998" rpy="-1.570796326794896558 0.021170584225393279665 1.570796326794896558" />
    <parent link="built" />
    <child link="rod1" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="rod2">
  </link>
  <link name="connecting_rod2">
  </link>
  <link name="sphere_3">
  </link>
  <joint name="closedloop1_B" type="revolute">
    <origin xyz="0 0 -0.002499999999999998751" rpy="1.880473962268720761e-55 -4.0583476162763403791e-55 -1.9618098062391555736" />
    <parent link="connecting_rod2" />
    <child link="sphere_3" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="sphere_4">
  </link>
  <joint name="closedloop2_A" type="revolute">
    <origin xyz="5.2041704279304212832e-18 0.05999999999999999778 0" rpy="-3.141592653589793116 -0 1.570796326794896558" />
    <parent link="connecting_rod2" />
    <child link="sphere_4" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free1_rod2" type="revolute">
    <origin xyz="-5.2041704279304212832e-18 0.040000000000000000833 -0.0024999999999999996184" rpy="-2.5639079630131276433e-26 2.4799494635820430051e-26 1.6300352109594598639e-51" />
    <parent link="rod2" />
    <child link="connecting_rod2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="mot1_rod2" type="revolute">
    <origin xyz="0.0050000000000000001041 0.010000000000000001943 0.050000000000000002776" rpy="-1.570796326794896558 2.7817834526774081734e-52 1.570796326794896558" />
    <parent link="built" />
    <child link="rod2" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="transmission_rod">
  </link>
  <link name="transmission">
  </link>
  <link name="transmission_connecting_rod">
  </link>
  <link name="sphere_5">
  </link>
  <joint name="closedloop3_A" type="revolute">
    <origin xyz="6.0715321659188248304e-18 0.05999999999999999778 1.7347234759768070944e-18" rpy="-3.141592653589793116 -1.6250533601386852917e-33 -3.141592653589793116" />
    <parent link="transmission_connecting_rod" />
    <child link="sphere_5" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free3_rod3" type="revolute">
    <origin xyz="-0.0099999999999999915345 0.0080000000000000105749 -0.002499999999999998751" rpy="1.8201011498345231359e-16 -6.013629783791155957e-16 -1.5707963267949633934" />
    <parent link="transmission" />
    <child link="transmission_connecting_rod" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <link name="sphere_6">
  </link>
  <joint name="closedloop1_A" type="revolute">
    <origin xyz="1.7347234759768070944e-17 0.008000000000000003636 0" rpy="5.1342448982226077446e-17 2.2017968259951186298e-16 -1.5707963267949633934" />
    <parent link="transmission" />
    <child link="sphere_6" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free2_rod3" type="revolute">
    <origin xyz="-3.4694469519536141888e-18 0.040000000000000007772 -0.0025000000000000013531" rpy="-5.0342327325063659791e-26 7.3518619293218564457e-26 1.5707963267949036634" />
    <parent link="transmission_rod" />
    <child link="transmission" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
  <joint name="free1_rod3" type="revolute">
    <origin xyz="0.0075000000000001766642 0.012070552360820205329 0.057727406610312198554" rpy="-1.570796326794896558 3.5527136788004875187e-15 1.570796326794896558" />
    <parent link="built" />
    <child link="transmission_rod" />
    <axis xyz="0 0 1" />
    <limit effort="1" velocity="20" />
    <joint_properties friction="0.0" />
  </joint>
</robot>
