<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"><collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="upper">
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.04" length="0.4"/></geometry></collision>
    <collision><origin xyz="0 0 0.4"/><geometry><sphere radius="0.04"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="fore"><collision><origin xyz="0 0 0.1" rpy="0 1.57 0"/><geometry><mesh filename="../meshes/beer_can.obj" scale="1 1 2"/></geometry></collision></link>
  <link name="finger"/>
  <link name="finger2"/>
  <link name="slider"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="continuous"><parent link="upper"/><child link="fore"/><origin xyz="0 0 0.4" rpy="1.57 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="j3" type="prismatic"><parent link="fore"/><child link="finger"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="1"/></joint>
  <joint name="j4" type="prismatic"><parent link="fore"/><child link="finger2"/><axis xyz="-1 0 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="1"/><mimic joint="j3" multiplier="1" offset="0"/></joint>
  <joint name="j5" type="fixed"><parent link="base"/><child link="slider"/><origin xyz="1 0 0"/></joint>
</robot>
