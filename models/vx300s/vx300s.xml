<!--
  ViperX 300s (Trossen / Interbotix), written for MuJoCo 2.2.2 from the same numbers as
  vx300s.urdf: identical body offsets, joint axes and limits, and the URDF inertials rotated into
  each link frame (fullinertia, COM as pos). Every URDF link is a body here, so masses compare
  one to one by name.

  Geometry comes twice. What collides is simple primitives shaped like the links (geom group 3,
  which MuJoCo's default mjvOption hides). What is drawn is the Interbotix ViperX 300s meshes
  (meshes/, Trossen Robotics' interbotix_xsarm_descriptions, BSD 3-Clause: meshes/LICENSE), each
  placed as the <visual> origin of its link in Interbotix's vx300s.urdf.xacro (URDF rpy, fixed
  axes X-Y-Z, R = Rz(y) Ry(p) Rx(r), converted to quat; mm, so scale 0.001), in geom group 2 with
  contype = conaffinity = 0: they never collide and, the bodies having explicit inertials, add no
  mass. The optional AR-tag accessory (vx300s_11_ar_tag.stl, off by default in Interbotix's
  description, and not a link of vx300s.urdf) is not shown: the arm we model carries none.
  convexhull="false": MuJoCo would otherwise build a hull of every mesh for collision, which
  visual-only meshes never use (it costs some 30 ms per compile). Mesh files resolve against the
  main model's directory, so models/scene_box.xml names meshdir again for its include.

  Two deliberate departures from the URDF, both in the gripper:
  - the 'gripper' continuous joint (servo horn) is welded; the finger slides it drives are modelled
    instead, right finger tied to the left by an equality (right = -left) as the URDF mimic says;
  - the three 1 g frame markers (ee_arm_link, fingers_link, ee_gripper_link) keep their mass but get
    1e-7 kg m^2 instead of the URDF's 1e-4 kg m^2 placeholder, which would give a 1 g body a
    0.3 m radius of gyration and double the rotational inertia of the whole wrist end.

  Servo model (position actuators, one per joint; numbers derived from the ROBOTIS data):
    stiffness  K = tau_stall * (KPP/128) * (4096/2pi) / 885 = tau_stall * 4.6038 per rad
               (position P gain 800 -> PWM per pulse; PWM 885 = full duty = stall torque at rest)
               XM540-W270 (10.6 N m at 12 V): 48.80 N m/rad; dual XM540 (shoulder, elbow): 97.60;
               XM430-W350 (4.1 N m at 12 V): 18.88 N m/rad.
    forcerange the stall torque: 10.6, dual 21.2, XM430 4.1 N m.
    damping    the motor's torque-speed line, tau_stall / w_no_load (back-EMF, present at any duty):
               XM540 10.6 / 3.1416 = 3.374; dual 6.748; XM430 4.1 / 4.817 = 0.851 N m s/rad.
    armature   reflected rotor inertia N^2 J_rotor with assumed coreless rotors of 2.0 g cm^2
               (XM540, N = 272.5): 0.01485, dual 0.0297; 0.9 g cm^2 (XM430, N = 353.5): 0.01125.
    no frictionloss: the URDF lists 0.1 N m, but MuJoCo's frictionloss is a soft constraint that
               lets a loaded joint creep for seconds (measured 0.13 mrad/s on the shoulder at Home
               two seconds after release), which reads as drift. Left out on purpose.
  The resulting gravity sag of a held pose is g(q)/K: about 0.04 rad on the shoulder at Home.
  The gripper servo runs in PWM mode on the real arm; here the fingers get a soft position servo
  (200 N/m, 10 N) that just holds an opening.
-->
<mujoco model="vx300s">
  <compiler angle="radian" autolimits="true" meshdir="meshes" convexhull="false"/>

  <default>
    <default class="vx300s">
      <geom contype="2" conaffinity="1" group="3" material="vx_black" condim="3" friction="1 0.005 0.0001"/>
      <site group="4" rgba="1 0.2 0.2 1" size="0.004"/>
      <default class="xm540">
        <joint damping="3.374" armature="0.01485"/>
        <position kp="48.80" forcerange="-10.6 10.6"/>
      </default>
      <default class="xm540_dual">
        <joint damping="6.748" armature="0.0297"/>
        <position kp="97.60" forcerange="-21.2 21.2"/>
      </default>
      <default class="xm430">
        <joint damping="0.851" armature="0.01125"/>
        <position kp="18.88" forcerange="-4.1 4.1"/>
      </default>
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2" material="vx_plastic"/>
      </default>
      <default class="finger">
        <joint type="slide" axis="0 1 0" damping="5" armature="0.001"/>
        <geom type="box" material="vx_pad"/>
        <position kp="200" forcerange="-10 10"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="vx_black" rgba="0.13 0.13 0.14 1"/>
    <material name="vx_grey" rgba="0.42 0.43 0.46 1"/>
    <material name="vx_pad" rgba="0.08 0.08 0.08 1"/>
    <material name="vx_plastic" rgba="0.09 0.09 0.10 1" specular="0.35" shininess="0.45"/>
    <mesh name="vx300s_1_base" file="vx300s_1_base.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_2_shoulder" file="vx300s_2_shoulder.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_3_upper_arm" file="vx300s_3_upper_arm.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_4_upper_forearm" file="vx300s_4_upper_forearm.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_5_lower_forearm" file="vx300s_5_lower_forearm.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_6_wrist" file="vx300s_6_wrist.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_7_gripper" file="vx300s_7_gripper.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_8_gripper_prop" file="vx300s_8_gripper_prop.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_9_gripper_bar" file="vx300s_9_gripper_bar.stl" scale="0.001 0.001 0.001"/>
    <mesh name="vx300s_10_gripper_finger" file="vx300s_10_gripper_finger.stl" scale="0.001 0.001 0.001"/>
  </asset>

  <worldbody>
    <body name="base_link" childclass="vx300s">
      <inertial pos="-0.0534774 -0.000562575 0.0205961" mass="0.969034"
                fullinertia="0.0017 0.006024 0.007162 -4.713e-05 8.415e-05 3.851e-06"/>
                <geom name="base_mesh" class="visual" mesh="vx300s_1_base" quat="0.7071068 0 0 0.7071068"/>
      <geom name="base" type="box" pos="-0.035 0 0.036" size="0.075 0.06 0.036"/>
      <geom name="base_plate" type="box" pos="-0.035 0 0.003" size="0.09 0.075 0.003" material="vx_grey"/>

      <body name="shoulder_link" pos="0 0 0.079">
        <inertial pos="0.000259233 -3.3552e-06 0.0116129" mass="0.798614"
                  fullinertia="0.001138 0.0009388 0.001201 1e-09 -5.9568e-06 -1.91e-08"/>
                  <geom name="shoulder_mesh" class="visual" mesh="vx300s_2_shoulder" pos="0 0 -0.003" quat="0.7071068 0 0 0.7071068"/>
        <joint name="waist" class="xm540" axis="0 0 1" range="-3.141582653589793 3.141582653589793"/>
        <geom name="shoulder_turret" type="cylinder" pos="0 0 0.012" size="0.05 0.012" material="vx_grey"/>
        <geom name="shoulder_block" type="box" pos="0 0 0.04" size="0.035 0.048 0.022"/>

        <body name="upper_arm_link" pos="0 0 0.04805">
          <inertial pos="0.0206949 4e-10 0.226459" mass="0.792592"
                    fullinertia="0.008937 0.008925 0.0009357 0 -0.001201 0"/>
                    <geom name="upper_arm_mesh" class="visual" mesh="vx300s_3_upper_arm" quat="0.7071068 0 0 0.7071068"/>
          <joint name="shoulder" class="xm540_dual" axis="0 1 0"
                 range="-1.8500490071139892 1.2566370614359172"/>
          <geom name="upper_arm" type="capsule" fromto="0 0 0.03 0.0 0 0.24" size="0.03"/>
          <geom name="upper_arm_knee" type="capsule" fromto="0 0 0.24 0.05955 0 0.3" size="0.03"/>

          <body name="upper_forearm_link" pos="0.05955 0 0.3">
            <inertial pos="0.105723 0 0" mass="0.322228"
                      fullinertia="0.0001524 0.001342 0.001441 -1.883e-05 -8.4064e-06 1.2564e-06"/>
                      <geom name="upper_forearm_mesh" class="visual" mesh="vx300s_4_upper_forearm"/>
            <joint name="elbow" class="xm540_dual" axis="0 1 0"
                   range="-1.7627825445142729 1.6057029118347832"/>
            <geom name="upper_forearm" type="capsule" fromto="0.03 0 0 0.2 0 0" size="0.026" material="vx_grey"/>

            <body name="lower_forearm_link" pos="0.2 0 0">
              <inertial pos="0.0513477 0.00680462 0" mass="0.414823"
                        fullinertia="0.0001753 0.0005269 0.0005911 8.528e-05 0 0"/>
                        <geom name="lower_forearm_mesh" class="visual" mesh="vx300s_5_lower_forearm" quat="0 1 0 0"/>
              <joint name="forearm_roll" class="xm540" axis="1 0 0"
                     range="-3.141582653589793 3.141582653589793"/>
              <geom name="lower_forearm" type="box" pos="0.05 0 0" size="0.05 0.026 0.024"/>

              <body name="wrist_link" pos="0.1 0 0">
                <inertial pos="0.046743 -7.6652e-06 0.010565" mass="0.115395"
                          fullinertia="4.514e-05 4.631e-05 5.27e-05 -1.95e-08 -4.2002e-06 2.3e-09"/>
                          <geom name="wrist_mesh" class="visual" mesh="vx300s_6_wrist" quat="0.7071068 0 0 0.7071068"/>
                <joint name="wrist_angle" class="xm540" axis="0 1 0"
                       range="-1.8675022996339325 2.234021442552742"/>
                <geom name="wrist" type="capsule" fromto="0.012 0 0 0.055 0 0" size="0.022" material="vx_grey"/>

                <body name="gripper_link" pos="0.069744 0 0">
                  <inertial pos="0.023001 0 0.011523" mass="0.097666"
                            fullinertia="2.436e-05 3.268e-05 2.119e-05 0 -2.785e-07 0"/>
                            <geom name="gripper_mesh" class="visual" mesh="vx300s_7_gripper" pos="-0.02 0 0" quat="0.7071068 0 0 0.7071068"/>
                  <joint name="wrist_rotate" class="xm430" axis="1 0 0"
                         range="-3.141582653589793 3.141582653589793"/>
                  <geom name="gripper_servo" type="box" pos="0.022 0 0.004" size="0.02 0.017 0.024"/>
                  <site name="pinch" pos="0.1 0 0"/>

                  <body name="ee_arm_link" pos="0.042825 0 0">
                    <inertial pos="0 0 0" mass="0.001" diaginertia="1e-07 1e-07 1e-07"/>

                    <body name="gripper_prop_link" pos="0.005675 0 0">
                      <inertial pos="0.002378 2.85e-08 0" mass="0.008009"
                                fullinertia="4.2979e-06 2.0386e-06 2.3796e-06 0 0 6.559e-07"/>
                                <geom name="gripper_prop_mesh" class="visual" mesh="vx300s_8_gripper_prop" pos="-0.0685 0 0" quat="0.7071068 0 0 0.7071068"/>
                      <geom name="gripper_horn" type="cylinder" euler="0 1.5707963267948966 0"
                            pos="0.003 0 0" size="0.018 0.003" material="vx_grey"/>
                    </body>

                    <body name="gripper_bar_link" pos="0 0 0">
                      <inertial pos="0.006794 -4.272e-07 -0.000776" mass="0.150986"
                                fullinertia="0.0003283 7.895e-05 0.0003095 1.2e-09 -1.7465e-06 1.341e-07"/>
                                <geom name="gripper_bar_mesh" class="visual" mesh="vx300s_9_gripper_bar" pos="-0.063 0 0" quat="0.7071068 0 0 0.7071068"/>
                      <geom name="gripper_bar" type="box" pos="0.014 0 0" size="0.01 0.066 0.014"/>

                      <body name="fingers_link" pos="0.025875 0 0">
                        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-07 1e-07 1e-07"/>

                        <body name="left_finger_link">
                          <inertial pos="0.017344 -0.0060692 0" mass="0.034796"
                                    fullinertia="1.255e-05 2.433e-05 1.417e-05 2.4004e-06 0 0"/>
                                    <geom name="left_finger_mesh" class="visual" mesh="vx300s_10_gripper_finger" pos="-0.0404 -0.0575 0" quat="0.5 -0.5 0.5 -0.5"/>
                          <joint name="left_finger" class="finger" range="0.021 0.057"/>
                          <geom name="left_finger_pad" class="finger" pos="0.021 0.006 0" size="0.022 0.006 0.012"/>
                        </body>

                        <body name="right_finger_link">
                          <inertial pos="0.017344 0.0060692 0" mass="0.034796"
                                    fullinertia="1.255e-05 2.433e-05 1.417e-05 2.4001e-06 0 0"/>
                                    <geom name="right_finger_mesh" class="visual" mesh="vx300s_10_gripper_finger" pos="-0.0404 0.0575 0" quat="0.5 0.5 0.5 0.5"/>
                          <joint name="right_finger" class="finger" range="-0.057 -0.021"/>
                          <geom name="right_finger_pad" class="finger" pos="0.021 -0.006 0" size="0.022 0.006 0.012"/>
                        </body>

                        <body name="ee_gripper_link" pos="0.0385 0 0">
                          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-07 1e-07 1e-07"/>
                          <site name="ee_gripper" pos="0 0 0"/>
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
    </body>
  </worldbody>

  <equality>
    <joint name="finger_mimic" joint1="right_finger" joint2="left_finger" polycoef="0 -1 0 0 0"/>
  </equality>

  <actuator>
    <position name="waist" class="xm540" joint="waist" ctrlrange="-3.141582653589793 3.141582653589793"/>
    <position name="shoulder" class="xm540_dual" joint="shoulder" ctrlrange="-1.8500490071139892 1.2566370614359172"/>
    <position name="elbow" class="xm540_dual" joint="elbow" ctrlrange="-1.7627825445142729 1.6057029118347832"/>
    <position name="forearm_roll" class="xm540" joint="forearm_roll" ctrlrange="-3.141582653589793 3.141582653589793"/>
    <position name="wrist_angle" class="xm540" joint="wrist_angle" ctrlrange="-1.8675022996339325 2.234021442552742"/>
    <position name="wrist_rotate" class="xm430" joint="wrist_rotate" ctrlrange="-3.141582653589793 3.141582653589793"/>
    <position name="gripper" class="finger" joint="left_finger" ctrlrange="0.021 0.057"/>
  </actuator>
</mujoco>
