<?xml version="1.0"?>
<!-- A 6-DOF serial arm sized like the CEA/Cybernetix Maestro of the paper (Sect. 5):
     about 1 m reach, every joint limited to ±1.0 rad and ±1.5 rad/s as in experiment 1.
     Joints 2, 3 and 5 pitch about parallel x axes, so with only them active the arm moves in
     the (y, z) plane like the paper's experiments 1 and 3. The dimensions are NOT the
     Maestro's (not published in the paper); see cases/robots/README.md.
     Chain at q = 0: the arm points along +y from a shoulder 0.3 m above the base. -->
<robot name="arm_6dof">
  <link name="base">
    <collision name="base_cylinder">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="body1">
    <collision name="body1_capsule">
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><capsule radius="0.08" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="body2">
    <collision name="body2_capsule">
      <origin xyz="0 0.225 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.07" length="0.45"/></geometry>
    </collision>
  </link>
  <link name="body3">
    <collision name="body3_capsule">
      <origin xyz="0 0.15 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.06" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="body4">
    <collision name="body4_cylinder">
      <origin xyz="0 0.05 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="body5">
    <collision name="body5_capsule">
      <origin xyz="0 0.075 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.045" length="0.15"/></geometry>
    </collision>
  </link>
  <link name="body6">
    <collision name="body6_sphere">
      <origin xyz="0 0.02 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <link name="tool"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="body1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" velocity="1.5" effort="1000"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="body1"/>
    <child link="body2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" velocity="1.5" effort="1000"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="body2"/>
    <child link="body3"/>
    <origin xyz="0 0.45 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" velocity="1.5" effort="1000"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="body3"/>
    <child link="body4"/>
    <origin xyz="0 0.3 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" velocity="1.5" effort="500"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="body4"/>
    <child link="body5"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" velocity="1.5" effort="500"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="body5"/>
    <child link="body6"/>
    <origin xyz="0 0.15 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" velocity="1.5" effort="500"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="body6"/>
    <child link="tool"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
  </joint>
</robot>
