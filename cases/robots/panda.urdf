<?xml version="1.0"?>
<!-- Franka Emika Panda, 7 DOF, arm only (no hand).
     Kinematics: Franka's modified (Craig) Denavit-Hartenberg table, FCI documentation
     "Robot and interface specifications" (frankaemika.github.io/docs/control_parameters.html,
     values as published 2017-2023; written here from that table on 2024-12, not copied):
       joint  a [m]     d [m]   alpha [rad]
       1      0         0.333   0
       2      0         0       -pi/2
       3      0         0.316   pi/2
       4      0.0825    0       pi/2
       5     -0.0825    0.384   -pi/2
       6      0         0       pi/2
       7      0.088     0       pi/2
       flange 0         0.107   0
     Each joint origin below is Rot_x(alpha) Trans_x(a) Trans_z(d) of that table.
     Limits (same page, "Limits for Panda"): q_min/q_max [rad], dq_max [rad/s], tau_max
     [N m]. Acceleration limits there (15, 7.5, 10, 12.5, 15, 20, 20 rad/s^2) have no URDF
     field; case files must give them.
     Collision shapes: hand-made approximations by capsules, cylinders and spheres (not
     Franka's meshes); see cases/robots/README.md. -->
<robot name="panda">
  <link name="panda_link0">
    <collision name="link0_cylinder">
      <origin xyz="-0.04 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="panda_link1">
    <collision name="link1_capsule">
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><capsule radius="0.07" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="panda_link2">
    <collision name="link2_capsule">
      <origin xyz="0 -0.1 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.07" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="panda_link3">
    <collision name="link3_capsule">
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><capsule radius="0.065" length="0.15"/></geometry>
    </collision>
    <collision name="link3_elbow_sphere">
      <origin xyz="0.0825 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>
  <link name="panda_link4">
    <collision name="link4_elbow_sphere">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>
  <link name="panda_link5">
    <collision name="link5_capsule">
      <origin xyz="0 0.03 -0.15" rpy="0 0 0"/>
      <geometry><capsule radius="0.06" length="0.18"/></geometry>
    </collision>
  </link>
  <link name="panda_link6">
    <collision name="link6_capsule">
      <origin xyz="0.044 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.055" length="0.088"/></geometry>
    </collision>
  </link>
  <link name="panda_link7">
    <collision name="link7_cylinder">
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
    </collision>
  </link>
  <link name="panda_link8"/>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.1750" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
