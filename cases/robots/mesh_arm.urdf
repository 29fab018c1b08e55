<?xml version="1.0"?>
<!-- A 2-DOF arm whose first moving link's collision is a triangle mesh
     (meshes/box_0.4x0.1x0.1.stl, a 0.4 x 0.1 x 0.1 m box centred on its origin, made by
     meshes/make_box_stl.py). The equivalent primitive is a box of size "0.4 0.1 0.1" at the
     same origin: the geometry tests compare the two distances. -->
<robot name="mesh_arm">
  <link name="base">
    <collision name="base_box">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <collision name="link1_mesh">
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/box_0.4x0.1x0.1.stl" scale="1 1 1"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <collision name="link2_capsule">
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.04" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="1.5" effort="100"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.5" effort="100"/>
  </joint>
</robot>
