<robot name="isolated"><link name="r"/><link name="x"/><link name="y"/>
  <joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>
  <joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint>
</robot>
