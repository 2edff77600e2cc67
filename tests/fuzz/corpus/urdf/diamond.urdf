<robot name="diamond"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="bd" type="fixed"><parent link="b"/><child link="d"/></joint>
  <joint name="cd" type="fixed"><parent link="c"/><child link="d"/></joint>
</robot>
