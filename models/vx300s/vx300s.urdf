<?xml version="1.0"?>
<!--
  Trossen / Interbotix ViperX 300s (6 DOF), kinematics, limits and inertials as published in the
  Interbotix description (vx300s.urdf.xacro): every parent->child origin is a pure translation.
  Joint limits in radians: waist/forearm_roll/wrist_rotate +-(pi - 1e-5); shoulder [-106, 72] deg;
  elbow [-101, 92] deg; wrist_angle [-107, 128] deg. Inertial tensors are given in the frame rotated
  by the inertial rpy, as in the original. Visual and collision shapes live in the MJCF
  (vx300s.xml); this file is the kinematic and mass reference the core SerialChain is built from.
-->
<robot name="vx300s">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.0534774 -0.000562575 0.0205961" rpy="0 0 1.5707963267948966"/>
      <mass value="0.969034"/>
      <inertia ixx="0.006024" iyy="0.0017" izz="0.007162" ixy="4.713e-5" ixz="3.851e-6" iyz="-8.415e-5"/>
    </inertial>
  </link>

  <joint name="waist" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.079" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141582653589793" upper="3.141582653589793" velocity="3.141592653589793" effort="10"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="shoulder_link">
    <inertial>
      <origin xyz="0.000259233 -3.3552e-6 0.0116129" rpy="0 0 1.5707963267948966"/>
      <mass value="0.798614"/>
      <inertia ixx="0.0009388" iyy="0.001138" izz="0.001201" ixy="-1.0e-9" ixz="-1.91e-8" iyz="5.9568e-6"/>
    </inertial>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.04805" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8500490071139892" upper="1.2566370614359172" velocity="3.141592653589793" effort="20"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0.0206949 4e-10 0.226459" rpy="0 0 1.5707963267948966"/>
      <mass value="0.792592"/>
      <inertia ixx="0.008925" iyy="0.008937" izz="0.0009357" ixy="0" ixz="0" iyz="0.001201"/>
    </inertial>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="upper_forearm_link"/>
    <origin xyz="0.05955 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7627825445142729" upper="1.6057029118347832" velocity="3.141592653589793" effort="15"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="upper_forearm_link">
    <inertial>
      <origin xyz="0.105723 0 0" rpy="0 0 0"/>
      <mass value="0.322228"/>
      <inertia ixx="0.0001524" iyy="0.001342" izz="0.001441" ixy="-1.883e-5" ixz="-8.4064e-6" iyz="1.2564e-6"/>
    </inertial>
  </link>

  <joint name="forearm_roll" type="revolute">
    <parent link="upper_forearm_link"/>
    <child link="lower_forearm_link"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141582653589793" upper="3.141582653589793" velocity="3.141592653589793" effort="2"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="lower_forearm_link">
    <inertial>
      <origin xyz="0.0513477 0.00680462 0" rpy="3.141592653589793 0 0"/>
      <mass value="0.414823"/>
      <inertia ixx="0.0001753" iyy="0.0005269" izz="0.0005911" ixy="-8.528e-5" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="wrist_angle" type="revolute">
    <parent link="lower_forearm_link"/>
    <child link="wrist_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8675022996339325" upper="2.234021442552742" velocity="3.141592653589793" effort="5"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="wrist_link">
    <inertial>
      <origin xyz="0.046743 -7.6652e-6 0.010565" rpy="0 0 1.5707963267948966"/>
      <mass value="0.115395"/>
      <inertia ixx="4.631e-5" iyy="4.514e-5" izz="5.27e-5" ixy="1.95e-8" ixz="2.3e-9" iyz="4.2002e-6"/>
    </inertial>
  </link>

  <joint name="wrist_rotate" type="revolute">
    <parent link="wrist_link"/>
    <child link="gripper_link"/>
    <origin xyz="0.069744 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141582653589793" upper="3.141582653589793" velocity="3.141592653589793" effort="1"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="gripper_link">
    <inertial>
      <origin xyz="0.023001 0 0.011523" rpy="0 0 1.5707963267948966"/>
      <mass value="0.097666"/>
      <inertia ixx="3.268e-5" iyy="2.436e-5" izz="2.119e-5" ixy="0" ixz="0" iyz="2.785e-7"/>
    </inertial>
  </link>

  <joint name="ee_arm" type="fixed">
    <parent link="gripper_link"/>
    <child link="ee_arm_link"/>
    <origin xyz="0.042825 0 0" rpy="0 0 0"/>
  </joint>

  <link name="ee_arm_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="gripper" type="continuous">
    <parent link="ee_arm_link"/>
    <child link="gripper_prop_link"/>
    <origin xyz="0.005675 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit velocity="3.141592653589793" effort="1"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="gripper_prop_link">
    <inertial>
      <origin xyz="0.002378 2.85e-8 0" rpy="0 0 1.5707963267948966"/>
      <mass value="0.008009"/>
      <inertia ixx="2.0386e-6" iyy="4.2979e-6" izz="2.3796e-6" ixy="0" ixz="6.559e-7" iyz="0"/>
    </inertial>
  </link>

  <joint name="gripper_bar" type="fixed">
    <parent link="ee_arm_link"/>
    <child link="gripper_bar_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="gripper_bar_link">
    <inertial>
      <origin xyz="0.006794 -4.272e-7 -0.000776" rpy="0 0 1.5707963267948966"/>
      <mass value="0.150986"/>
      <inertia ixx="7.895e-5" iyy="0.0003283" izz="0.0003095" ixy="-1.2e-9" ixz="1.341e-7" iyz="1.7465e-6"/>
    </inertial>
  </link>

  <joint name="ee_bar" type="fixed">
    <parent link="gripper_bar_link"/>
    <child link="fingers_link"/>
    <origin xyz="0.025875 0 0" rpy="0 0 0"/>
  </joint>

  <link name="fingers_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="left_finger" type="prismatic">
    <parent link="fingers_link"/>
    <child link="left_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.021" upper="0.057" velocity="1" effort="5"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="left_finger_link">
    <inertial>
      <origin xyz="0.017344 -0.0060692 0" rpy="3.141592653589793 3.141592653589793 1.5707963267948966"/>
      <mass value="0.034796"/>
      <inertia ixx="2.433e-5" iyy="1.255e-5" izz="1.417e-5" ixy="-2.4004e-6" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="right_finger" type="prismatic">
    <parent link="fingers_link"/>
    <child link="right_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.057" upper="-0.021" velocity="1" effort="5"/>
    <mimic joint="left_finger" multiplier="-1" offset="0"/>
    <dynamics friction="0.1"/>
  </joint>

  <link name="right_finger_link">
    <inertial>
      <origin xyz="0.017344 0.0060692 0" rpy="0 3.141592653589793 1.5707963267948966"/>
      <mass value="0.034796"/>
      <inertia ixx="2.433e-5" iyy="1.255e-5" izz="1.417e-5" ixy="2.4001e-6" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="ee_gripper" type="fixed">
    <parent link="fingers_link"/>
    <child link="ee_gripper_link"/>
    <origin xyz="0.0385 0 0" rpy="0 0 0"/>
  </joint>

  <link name="ee_gripper_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
