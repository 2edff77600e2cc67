<robot name="p"><link name="a"><collision><geometry><mesh filename="package://meshes/bowl.obj"/></geometry></collision></link>
<link name="b"><collision><geometry><mesh filename="file:///nonexistent.obj"/></geometry></collision></link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="1" upper="0" velocity="1" effort="1"/></joint></robot>
