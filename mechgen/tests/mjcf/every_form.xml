<!-- A held-out test model of mechgen's MJCF importer: every orientation form,
     degrees and a mixed eulerseq, nested default classes with childclass,
     hinge/slide/ball joints with pos, ref and ranges, a floating root, a site
     tip, a connect to the world and a weld with relpose. Not a real robot. -->
<mujoco model="every-form">
  <compiler angle="degree" eulerseq="zYx"/>
  <default>
    <joint axis="0 1 0"/>
    <geom size="0.02" mass="0.1"/>
    <default class="arm">
      <joint range="-90 90" damping="0.1"/>
      <default class="wrist">
        <joint pos="0.01 0.02 -0.03" axis="1 1 0" range="0 60"/>
        <site quat="0.9 0.1 -0.2 0.3"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="root" pos="0.1 -0.2 0.8" euler="10 20 30">
      <freejoint name="float"/>
      <geom type="sphere"/>
      <body name="link1" pos="0 0 0.1" axisangle="1 2 3 40" childclass="arm">
        <joint name="shoulder" ref="15" pos="0 0 0.05"/>
        <geom type="sphere"/>
        <body name="link2" pos="0.3 0 0" xyaxes="0 1 0 -1 0.2 0.1">
          <joint name="elbow" type="hinge" axis="0 0 1" ref="-30" range="-120 10"/>
          <joint name="twist" axis="1 0 0" limited="false" range="-1 1"/>
          <geom type="sphere"/>
          <body name="slider" pos="0.25 0.01 0" zaxis="0.2 -0.3 1">
            <joint name="extend" type="slide" axis="0 0 1" ref="0.05" range="0 0.2"/>
            <geom type="sphere"/>
            <body name="hand" pos="0 0 0.1" quat="0.5 0.5 -0.5 0.5" childclass="wrist">
              <joint name="roll"/>
              <joint name="wrist" type="ball"/>
              <geom type="sphere"/>
              <site name="tool" pos="0 0 0.07"/>
            </body>
          </body>
        </body>
      </body>
      <body name="strut" pos="0 0.2 0" zaxis="0 0 -1">
        <joint name="strut_pitch" pos="0.02 0 0" axis="0 1 0.5"/>
        <geom type="sphere"/>
        <body name="strut_end" pos="0.3 0 0" euler="0 90 0">
          <joint name="strut_spin" axis="0 0 1"/>
          <geom type="sphere"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="to_ground" body1="strut_end" anchor="0.1 0 0"/>
    <weld name="grip" body1="hand" body2="strut_end" relpose="0.01 0.02 0.03 0.9 0.1 0.1 0.1"/>
  </equality>
  <actuator>
    <motor joint="shoulder"/>
    <position joint="elbow"/>
    <motor joint="extend"/>
  </actuator>
</mujoco>
