<?xml version="1.0"?>
<!-- A three-joint arm laid out like franka_description: a mesh by package://, a
     <safety_controller> on joint1, a continuous joint3. -->
<robot name="mini">
  <link name="base"/>
  <link name="l1">
    <collision>
      <geometry><mesh filename="package://mini_description/meshes/box.stl" scale="0.1 0.1 0.1"/></geometry>
    </collision>
  </link>
  <link name="l2"/>
  <link name="l3"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.1" effort="87"/>
    <safety_controller soft_lower_limit="-2.7" soft_upper_limit="2.7" k_position="100" k_velocity="40"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.7" velocity="2.1" effort="87"/>
  </joint>
  <joint name="joint3" type="continuous">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit velocity="2.6" effort="12"/>
  </joint>
</robot>
