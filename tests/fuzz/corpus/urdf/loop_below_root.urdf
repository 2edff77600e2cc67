<robot name="loopy">
  <link name="world"/>
  <link name="gripper_frame"/>
  <link name="plate"/>
  <joint name="world_to_gripper" type="fixed"><parent link="world"/><child link="gripper_frame"/></joint>
  <joint name="gripper_to_plate" type="fixed"><parent link="gripper_frame"/><child link="plate"/></joint>
  <joint name="plate_to_gripper" type="fixed"><parent link="plate"/><child link="gripper_frame"/></joint>
</robot>
