<!--
  Franka Research 3 arm with a Franka-style parallel hand, written for Hi-Viscont from primitive
  geoms. Body frames reproduce Franka's modified DH table exactly (every joint a hinge about its
  body's z axis): a = (0, 0, 0, 0.0825, -0.0825, 0, 0.088), d = (0.333, 0, 0.316, 0, 0.384, 0, 0),
  alpha = (0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2), flange 0.107 m along link7 z.
  Joint, velocity and torque limits are FR3's. Link masses are plausible, not identified values.
  The arm links are visual only (no contacts); the hand and fingers collide.
  The tool centre point (site "tcp") is 0.1034 m along the hand z axis, between the finger pads.
-->
<mujoco model="fr3">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="fr3">
      <joint type="hinge" axis="0 0 1" armature="0.1" damping="1.0"/>
      <geom contype="0" conaffinity="0" group="2" rgba="0.92 0.92 0.94 1"/>
      <default class="fr3_dark">
        <geom rgba="0.25 0.25 0.27 1"/>
      </default>
      <default class="fr3_finger">
        <joint type="slide" axis="0 1 0" range="0 0.04" armature="0.01" damping="5"/>
        <geom contype="1" conaffinity="1" condim="4" friction="1.0 0.02 0.0001" rgba="0.25 0.25 0.27 1"/>
      </default>
      <default class="fr3_pad">
        <geom type="box" contype="1" conaffinity="1" condim="4" priority="1" friction="1.5 0.05 0.0001"
              solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.12 0.12 0.12 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="fr3_link0" childclass="fr3">
      <geom type="cylinder" pos="0 0 0.07" size="0.09 0.07"/>
      <geom type="box" pos="-0.06 0 0.04" size="0.1 0.08 0.04" class="fr3_dark"/>
      <body name="fr3_link1" pos="0 0 0.333" gravcomp="1">
        <inertial pos="0.0039 0.0021 -0.0475" mass="4.97" diaginertia="0.0703 0.0706 0.0091"/>
        <joint name="fr3_joint1" range="-2.7437 2.7437" actuatorfrcrange="-87 87"/>
        <geom type="capsule" fromto="0 0 -0.19 0 0 -0.06" size="0.065"/>
        <geom type="cylinder" fromto="0 0.06 0 0 -0.06 0" size="0.065"/>
        <body name="fr3_link2" quat="1 -1 0 0" gravcomp="1">
          <inertial pos="-0.0031 -0.0287 0.0035" mass="0.646" diaginertia="0.0079 0.0281 0.0259"/>
          <joint name="fr3_joint2" range="-1.7837 1.7837" actuatorfrcrange="-87 87"/>
          <geom type="capsule" fromto="0 0 0 0 -0.20 0" size="0.06"/>
          <body name="fr3_link3" pos="0 -0.316 0" quat="1 1 0 0" gravcomp="1">
            <inertial pos="0.0275 0.0393 -0.0665" mass="3.228" diaginertia="0.0372 0.0361 0.0108"/>
            <joint name="fr3_joint3" range="-2.9007 2.9007" actuatorfrcrange="-87 87"/>
            <geom type="capsule" fromto="0 0 -0.11 0 0 -0.02" size="0.06"/>
            <geom type="capsule" fromto="0 0 0 0.0825 0 0" size="0.055" class="fr3_dark"/>
            <body name="fr3_link4" pos="0.0825 0 0" quat="1 1 0 0" gravcomp="1">
              <inertial pos="-0.0532 0.1044 0.0275" mass="3.587" diaginertia="0.0259 0.0196 0.0283"/>
              <joint name="fr3_joint4" range="-3.0421 -0.1518" actuatorfrcrange="-87 87"/>
              <geom type="cylinder" fromto="0 0 -0.055 0 0 0.055" size="0.055"/>
              <geom type="capsule" fromto="-0.02 0.05 0 -0.0825 0.13 0" size="0.055"/>
              <body name="fr3_link5" pos="-0.0825 0.384 0" quat="1 -1 0 0" gravcomp="1">
                <inertial pos="-0.0119 0.0413 -0.0384" mass="1.225" diaginertia="0.0355 0.0294 0.0086"/>
                <joint name="fr3_joint5" range="-2.8065 2.8065" actuatorfrcrange="-12 12"/>
                <geom type="capsule" fromto="0 0 -0.25 0 0 -0.08" size="0.05"/>
                <geom type="capsule" fromto="0 0.03 -0.06 0 0.07 -0.01" size="0.035"/>
                <body name="fr3_link6" quat="1 1 0 0" gravcomp="1">
                  <inertial pos="0.0601 -0.0141 -0.0105" mass="1.666" diaginertia="0.002 0.004 0.005"/>
                  <joint name="fr3_joint6" range="0.5445 4.5169" actuatorfrcrange="-12 12"/>
                  <geom type="cylinder" fromto="0 0 -0.045 0 0 0.02" size="0.05" class="fr3_dark"/>
                  <geom type="capsule" fromto="0 0 0 0.088 0 0" size="0.045"/>
                  <body name="fr3_link7" pos="0.088 0 0" quat="1 1 0 0" gravcomp="1">
                    <inertial pos="0.0105 0.0043 0.0617" mass="0.735" diaginertia="0.0125 0.0100 0.0048"/>
                    <joint name="fr3_joint7" range="-3.0159 3.0159" actuatorfrcrange="-12 12"/>
                    <geom type="cylinder" fromto="0 0 -0.03 0 0 0.1" size="0.045" class="fr3_dark"/>
                    <site name="flange" pos="0 0 0.107" size="0.005" group="4"/>
                    <!-- Franka hand: mounted on the flange turned -45 degrees about z. -->
                    <body name="fr3_hand" pos="0 0 0.107" quat="0.9238795325 0 0 -0.3826834324" gravcomp="1">
                      <inertial pos="0 0 0.03" mass="0.73" diaginertia="0.0025 0.0010 0.0017"/>
                      <geom name="hand_body" type="box" pos="0 0 0.031" size="0.023 0.095 0.027"
                            contype="1" conaffinity="1"/>
                      <geom type="cylinder" pos="0 0 0.003" size="0.04 0.003" class="fr3_dark"/>
                      <site name="tcp" pos="0 0 0.1034" size="0.004" rgba="1 0 0 1" group="4"/>
                      <body name="fr3_left_finger" pos="0 0 0.0584" gravcomp="1">
                        <inertial pos="0 0.01 0.03" mass="0.015" diaginertia="2.4e-6 2.4e-6 5e-7"/>
                        <joint name="fr3_finger_joint1" class="fr3_finger"/>
                        <geom name="left_finger" type="box" pos="0 0.011 0.027" size="0.01 0.005 0.027" class="fr3_finger"/>
                        <geom name="left_pad" pos="0 0.003 0.045" size="0.009 0.003 0.009" class="fr3_pad"/>
                      </body>
                      <body name="fr3_right_finger" pos="0 0 0.0584" gravcomp="1">
                        <inertial pos="0 -0.01 0.03" mass="0.015" diaginertia="2.4e-6 2.4e-6 5e-7"/>
                        <joint name="fr3_finger_joint2" class="fr3_finger" axis="0 -1 0"/>
                        <geom name="right_finger" type="box" pos="0 -0.011 0.027" size="0.01 0.005 0.027" class="fr3_finger"/>
                        <geom name="right_pad" pos="0 -0.003 0.045" size="0.009 0.003 0.009" class="fr3_pad"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="fr3_left_finger" body2="fr3_right_finger"/>
  </contact>

  <tendon>
    <!-- Opening of one finger: the mean of the two coupled finger joints. -->
    <fixed name="fr3_gripper">
      <joint joint="fr3_finger_joint1" coef="0.5"/>
      <joint joint="fr3_finger_joint2" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="fr3_finger_joint1" joint2="fr3_finger_joint2" solref="0.005 1" solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <!-- Position servos on joint angles; gravity is compensated by gravcomp on the link bodies. -->
    <position name="fr3_act1" joint="fr3_joint1" kp="4500" kv="450" ctrlrange="-2.7437 2.7437" forcerange="-87 87"/>
    <position name="fr3_act2" joint="fr3_joint2" kp="4500" kv="450" ctrlrange="-1.7837 1.7837" forcerange="-87 87"/>
    <position name="fr3_act3" joint="fr3_joint3" kp="3500" kv="350" ctrlrange="-2.9007 2.9007" forcerange="-87 87"/>
    <position name="fr3_act4" joint="fr3_joint4" kp="3500" kv="350" ctrlrange="-3.0421 -0.1518" forcerange="-87 87"/>
    <position name="fr3_act5" joint="fr3_joint5" kp="2000" kv="100" ctrlrange="-2.8065 2.8065" forcerange="-12 12"/>
    <position name="fr3_act6" joint="fr3_joint6" kp="2000" kv="100" ctrlrange="0.5445 4.5169" forcerange="-12 12"/>
    <position name="fr3_act7" joint="fr3_joint7" kp="2000" kv="100" ctrlrange="-3.0159 3.0159" forcerange="-12 12"/>
    <!-- Hand: one servo on the coupled fingers, force-limited like Franka's hand (70 N continuous). -->
    <position name="fr3_gripper" tendon="fr3_gripper" kp="800" kv="20" ctrlrange="0 0.04" forcerange="-70 70"/>
  </actuator>
</mujoco>
