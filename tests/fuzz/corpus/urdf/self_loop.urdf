<robot name="self"><link name="a"/><link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bb" type="fixed"><parent link="b"/><child link="b"/></joint>
</robot>
