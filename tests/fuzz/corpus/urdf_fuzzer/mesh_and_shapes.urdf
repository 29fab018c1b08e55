<robot name="m">
  <link name="base"><collision><geometry><cylinder radius="0.1" length="0.2"/></geometry></collision></link>
  <link name="arm"><collision><geometry><mesh filename="meshes/box_0.4x0.1x0.1.stl" scale="1 2 1"/></geometry></collision>
    <collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.2" rpy="0 1.5707963 0"/>
    <axis xyz="0 0 2"/><limit lower="-2" upper="2" velocity="1" effort="5"/></joint>
  <joint name="fixed" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0.4 0 0"/></joint>
</robot>
