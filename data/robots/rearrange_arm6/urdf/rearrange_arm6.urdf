<?xml version="1.0"?>
<!-- rearrange_arm6: a 6-joint arm (spherical wrist) with a parallel gripper. Meshes are package://
     URIs of the package whose package.xml names it rearrange_arm6_description (the directory is
     rearrange_arm6). At q = 0 the arm points straight up; joint 1 turns about z, joints 2, 3 and 5
     about y, joints 4 and 6 about the arm's axis. The URDF has no TCP link: the scene places it
     (docs/robots.md). -->
<robot name="rearrange_arm6">
  <link name="base_link">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/base.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/base.obj"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/shoulder.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/shoulder.obj"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/upper_arm.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/upper_arm.obj"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/forearm.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/forearm.obj"/></geometry></collision>
  </link>
  <link name="wrist_1_link">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/wrist_1.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/wrist_1.obj"/></geometry></collision>
  </link>
  <link name="wrist_2_link">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/wrist_2.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/wrist_2.obj"/></geometry></collision>
  </link>
  <link name="flange">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/flange.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/flange.obj"/></geometry></collision>
  </link>
  <link name="hand">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/hand.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/hand.obj"/></geometry></collision>
  </link>
  <link name="finger_left">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/finger.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/finger.obj"/></geometry></collision>
  </link>
  <link name="finger_right">
    <visual><geometry><mesh filename="package://rearrange_arm6_description/meshes/finger.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://rearrange_arm6_description/meshes/finger.obj"/></geometry></collision>
  </link>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.12"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="2.0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.13"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="100" velocity="2.0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 0 0.35"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="2.5"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0 0 0.20"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="30" velocity="3.0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.10"/><axis xyz="0 1 0"/>
    <limit lower="-2.1" upper="2.1" effort="30" velocity="3.0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="wrist_2_link"/><child link="flange"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="30" velocity="3.0"/>
  </joint>
  <joint name="hand_mount" type="fixed">
    <parent link="flange"/><child link="hand"/>
    <origin xyz="0 0 0.055"/>
  </joint>
  <!-- Fingers slide along the hand's y axis; the value is the finger centre's distance from the
       axis (0.045 open: inner faces 0.04 apart from the axis). The right finger mimics the left. -->
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/><child link="finger_left"/>
    <origin xyz="0 0 0.04"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.045" effort="20" velocity="0.1"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/><child link="finger_right"/>
    <origin xyz="0 0 0.04"/><axis xyz="0 -1 0"/>
    <mimic joint="finger_left_joint"/>
    <limit lower="0.0" upper="0.045" effort="20" velocity="0.1"/>
  </joint>
</robot>
