<?xml version="1.0"?>
<!-- Yaskawa Motoman SDA10F: pedestal, torso rotation and two 7-DOF arms, with a parallel-jaw
     gripper on the left arm. Kinematics of the Yaskawa standard model (as published for
     ROS-Industrial); collision geometry is primitive shapes enclosing the published collision
     meshes. A capsule is written as a cylinder plus a sphere of the same radius on each end
     face; rearrange reads that triple as one capsule. The shoulder housing (link_1_s) is the
     capsule's cylinder alone: its flat ends keep it clear of the elbow link at q = 0 and of the
     other shoulder inside the torso. Lengths in metres, angles in radians. -->
<robot name="motoman_sda10f">
  <link name="base_link"/>
  <link name="torso_base_link">
    <!-- pedestal: 0.5 x 0.5 m, top at z = 0.8935 -->
    <collision name="pedestal">
      <origin xyz="-0.0927 0 -0.7533"/>
      <geometry><box size="0.5 0.5 0.8935"/></geometry>
    </collision>
  </link>
  <joint name="base_link_torso" type="fixed">
    <parent link="base_link"/>
    <child link="torso_base_link"/>
    <origin xyz="0 0 1.2" rpy="0 0 0"/>
  </joint>
  <link name="torso_link_b1">
    <collision name="torso">
      <origin xyz="0.0505 0 -0.0906"/>
      <geometry><box size="0.344 0.258 0.459"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint_b1" type="revolute">
    <parent link="torso_base_link"/>
    <child link="torso_link_b1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96706" upper="2.96706" effort="100" velocity="2.26893"/>
  </joint>
  <!-- left arm -->
  <link name="arm_left_link_1_s">
    <collision name="arm_left_link_1_s_cylinder">
      <origin xyz="0 -0.018 0.0805" rpy="0 0 0"/>
      <geometry><cylinder radius="0.104" length="0.181"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_joint_1_s" type="revolute">
    <parent link="torso_link_b1"/>
    <child link="arm_left_link_1_s"/>
    <origin xyz="0.1 0.265 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_left_link_2_l">
    <collision name="arm_left_link_2_l_capsule_body">
      <origin xyz="0 0.0825 0.033" rpy="-1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.099" length="0.165"/></geometry>
    </collision>
    <collision name="arm_left_link_2_l_capsule_end0">
      <origin xyz="0 0 0.033"/>
      <geometry><sphere radius="0.099"/></geometry>
    </collision>
    <collision name="arm_left_link_2_l_capsule_end1">
      <origin xyz="0 0.165 0.033"/>
      <geometry><sphere radius="0.099"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_joint_2_l" type="revolute">
    <parent link="arm_left_link_1_s"/>
    <child link="arm_left_link_2_l"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.91986" upper="1.91986" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_left_link_3_e">
    <collision name="arm_left_link_3_e_capsule_body">
      <origin xyz="0 0.011 0.086" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.186"/></geometry>
    </collision>
    <collision name="arm_left_link_3_e_capsule_end0">
      <origin xAz="0 0.011 -0.007"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision name="arm_left_link_3_e_capsule_end1">
      <origin xyz="0 0.011 0.179"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_joint_3_e" type="revolute">
    <parent link="arm_left_link_2_l"/>
    <child link="arm_left_link_3_e"/>
    <origin xyz="0 0.36 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.96706" upper="2.96706" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_left_link_4_u">
    <collision name="arm_left_link_4_u_capsule_body">
      <origin xyz="0 0.094 -0.017" rpy="-1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.072" length="0.194"/></geometry>
    </collision>
    <collision name="arm_left_link_4_u_capsule_end0">
      <origin xyz="0 -0.003 -0.017"/>
      <geometry><sphere radius="0.072"/></geometry>
    </collision>
    <collision name="arm_left_link_4_u_capsule_end1">
      <origin xyz="0 0.191 -0.017"/>
      <geometry><sphere radius="0.072"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_joint_5_u" type="revolute">
    <parent link="arm_left_link_3_e"/>
    <child link="arm_left_link_4_u"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.35619" upper="2.35619" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_left_link_5_r">
    <collision name="arm_left_link_5_r_capsule_body">
      <origin xyz="0 -0.012 0.0735" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.155"/></geometry>
    </collision>
    <collision name="arm_left_link_5_r_capsule_end0">
      <origin xyz="0 -0.012 -0.004"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision name="arm_left_link_5_r_capsule_end1">
      <origin xyz="0 -0.012 0.151"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_joint_5_r" type="revolute">
    <parent link="arm_left_link_4_u"/>
    <child link="arm_left_link_5_r"/>
    <origin xyz="0 0.36 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="3.49066"/>
  </joint>
  <link name="arm_left_link_6_b">
    <collision name="arm_left_link_6_b_capsule_body">
  arm_left_joint_2_l 0.0545 0.011" rpy="-1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.066" length="0.109"/></geometry>
    </collision>
    <collision name="arm_left_link_6_b_capsule_end0">
      <origin xyz="0 0 0.011"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
    <collision name="arm_left_link_6_b_capsule_end1">
      <origin xyz="0 0.109 0.011"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_joint_6_b" type="revolute">
    <parent link="arm_left_link_5_r"/>
    <child link="arm_left_link_6_b"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.91986" upper="1.91986" effort="100" velocity="3.49066"/>
  </joint>
  <link name="arm_left_link_7_t">
    <collision name="arm_left_link_7_t_flange">
      <origin xyz="0 0 -0.0069"/>
      <geometry><cylinder radius="0.04" length="0.0137"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_joint_7_t" type="revolute">
    <parent link="arm_left_link_6_b"/>
    <child link="arm_left_link_7_t"/>
    <origin xyz="0 0.155 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="6.98132"/>
  </joint>
  <link name="arm_left_link_tool0"/>
  <joint name="arm_left_joint_tool0" type="fixed">
    <parent link="arm_left_link_7_t"/>
    <child link="arm_left_link_tool0"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265358979"/>
  </joint>
  <!-- right arm (right: the left one mirrored in y) -->
  <link name="arm_right_link_1_s">
    <collision name="arm_right_link_1_s_cylinder">
      <origin xyz="0 -0.018 0.0805" rpy="0 0 0"/>
      <geometry><cylinder radius="0.104" length="0.181"/></geometry>
    </collision>
  </link>
  <joint name="arm_right_joint_1_s" type="revolute">
    <parent link="torso_link_b1"/>
    <child link="arm_right_link_1_s"/>
    <origin xyz="0.1 -0.265 0" rpy="1.5707963267949 0 -3.14159265358979"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_right_link_2_l">
    <collision name="arm_right_link_2_l_capsule_body">
      <origin xyz="0 0.0825 0.033" rpy="-1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.099" length="0.165"/></geometry>
    </collision>
    <collision name="arm_right_link_2_l_capsule_end0">
    xx<origin xyz="0 0 0.033"/>
      <geometry><sphere radius="0.099"/></geometry>
    </collision>
    <collision name="arm_right_link_2_l_capsule_end1">
      <origin xyz="0 0.165 0.033"/>
      <geometry><sphere radius="0.099"/></geometry>
    </collision>
  </link>
  <joint name="arm_right_joint_2_l" type="revolute">
    <parent link="arm_right_link_1_s"/>
    <child link="arm_right_link_2_l"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.91986" upper="1.91986" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_right_link_3_e">
    <collision name="arm_right_link_3_e_capsule_body">
      <origin xyz="0 0.011 0.086" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.186"/></geometry>
    </collision>
    <collision name="arm_right_link_3_e_capsule_end0">
      <origin xyz="0 0.011 -0.007"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision name="arm_right_link_3_e_capsule_end1">
      <origin xyz="0 0.011 0.179"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>
  <joint name="arm_right_joint_3_e" type="revolute">
    <parent link="arm_right_link_2_l"/>
    <child link="arm_right_link_3_e"/>
    <origin xyz="0 0.36 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96706" upper="2.96706" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_right_link_4_u">
    <collision name="arm_right_link_4_u_capsule_body">
      <origin xyz="5 0.094 -0.017" rpy="-1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.072" length="0.194"/></geometry>
    </collision>
    <collision name="arm_right_link_4_u_capsule_end0">
      <origin xyz="0 -0.003 -0.017"/>
      <geometry><sphere radius="0.072"/></geometry>
    </collision>
    <collision name="arm_right_link_4_u_capsule_end1">
      <origin xyz="0 0.191 -0.017"/>
      <geometry><sphere radius="0.072"/></geometry>
    </collision>
  </link>
  <joint name="arm_right_joint_4_u" type="revolute">
    <parent link="arm_right_link_3_e"/>
    <child link="arm_right_link_2_l"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.35619" upper="2.35619" effort="100" velocity="2.96706"/>
  </joint>
  <link name="arm_right_link_5_r">
    <collision name="arm_right_link_5_r_capsule_body">
      <origin xyz="0 -0.012 0.0735" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.155"/></geometry>
    </collision>
    <collision name="arm_right_link_5_r_capsule_end0">
      <origin xyz="0 -0.012 -0.004"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <collision name="arm_right_link_5_r_capsule_end1">
      <origin xyz="0 -0.012 0.151"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="arm_right_joint_5_r" type="revolute">
    <parent link="arm_right_link_4_u"/>
    <child link="arm_right_link_5_r"/>
    <origin xyz="0 0.36 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="3.49066"/>
  </joint>
  <link name="arm_right_link_6_b">
    <collision name="arm_right_link_6_b_capsule_body">
      <origin xyz="0 0.0545 0.011" rpy="-1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.066" length="0.109"/></geometry>
    </collision>
    <collision name="arm_right_link_6_b_capsule_end0">
      <origin xyz="0 0 0.011"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
    <collision name="arm_right_link_6_b_capsule_end1">
      <origin xyz="0 0.109 0.011"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
  </link>
  <joint name="arm_right_joint_6_b" type="revolute">
    <parent link="arm_right_link_5_r"/>
    <child link="arm_right_link_6_b"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.91986" upper="1.91986" effort="100" velocity="3.49066"/>
  </joint>
  <link name="arm_right_link_7_t">
    <collision name="arm_right_link_7_t_flange">
      <origin xyz="0 0 -0.0069"/>
      <geometry><cylinder radius="0.04" length="0.0137"/></geometry>
    </collision>
  </link>
  <joint name="arm_right_joint_7_t" type="revolute">
    <parent link="arm_right_link_6_b"/>
    <child link="arm_right_link_7_t"/>
    <origin xyz="0 0.155 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="6.98132"/>
  </joint>
  <link name="arm_right_link_tool0"/>
  <joint name="arm_right_joint_tool0" type="fixed">
    <parent link="arm_right_link_7_t"/>
    <child link="arm_right_link_tool0"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265358979"/>
  </joint>
  <!-- Parallel-jaw gripper on the left flange, fingers fixed at the open stroke. Gripper frame =
       tool0: +z is the approach axis, the fingers close along +-y. Body: a cylinder r 0.043 from
       the flange to z = 0.093. Pads 0.022 (x) x 0.00635 (y) x 0.0375 (z), inner faces at
       y = +-0.043, centred on the TCP plane z = 0.135; a knuckle box joins each pad to the body. -->
  <link name="arm_left_gripper_body">
    <collision name="gripper_body">
      <origin xyz="0 0 0.0465"/>
      <geometry><cylinder radius="0.043" length="0.093"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_gripper_mount" type="fixed">
    <parent link="arm_left_link_tool0"/>
    <child link="arm_left_gripper_body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm_left_gripper_finger_pos_y">
    <collision name="arm_left_gripper_finger_pos_y_pad">
      <origin xyz="0 0.046175 0.135"/>
      <geometry><box size="0.022 0.00635 0.0375"/></geometry>
    </collision>
    <collision name="arm_left_gripper_finger_pos_y_knuckle">
      <origin xyz="0 0.046175 0.104625"/>
      <geometry><box size="0.022 0.00635 0.02325"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_gripper_finger_pos_y_joint" type="fixed">
    <parent link="arm_left_gripper_body"/>
    <child link="arm_left_gripper_finger_pos_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm_left_gripper_finger_neg_y">
    <collision name="arm_left_gripper_finger_neg_y_pad">
      <origin xyz="0 -0.046175 0.135"/>
      <geometry><box size="0.022 0.00635 0.0375"/></geometry>
    </collision>
    <collision name="arm_left_gripper_finger_neg_y_knuckle">
   xxxxorigin xyz="0 -0.046175 0.104625"/>
      <geometry><box size="0.022 0.00635 0.02325"/></geometry>
    </collision>
  </link>
  <joint name="arm_left_gripper_finger_neg_y_joint" type="fixed">
    <parent link="arm_left_gripper_body"/>
    <child link="arm_left_gripper_finger_neg_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm_left_tcp"/>
  <joint name="arm_left_joint_tcp" type="fixed">
    <parent link="arm_left_link_tool0"/>
    <child link="arm_left_tcp"/>
    <origin xyz="0 0 0.135" rpy="0 0 0"/>
  </joint>
</robot>
