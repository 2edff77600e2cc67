<?xml version="1.0"?>
<package format="3">
  <name>rearrange_arm6_description</name>
  <version>1.0.0</version>
  <description>
    A 6-joint arm with a parallel gripper, written for rearrange: URDF, collision meshes and a
    MoveIt-style configuration (config/rearrange_arm6.srdf, config/joint_limits.yaml).
  </description>
  <maintainer email="rearrange@example.org">rearrange</maintainer>
  <license>BSD-3-Clause</license>
</package>
