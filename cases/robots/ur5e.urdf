<?xml version="1.0"?>
<!-- Universal Robots UR5e, 6 DOF.
     Kinematics: UR's published standard Denavit-Hartenberg parameters for the UR5e
     ("DH parameters for calculations of kinematics and dynamics", universal-robots.com
     support article; values as published since 2018, written here 2024-12):
       joint  theta  a [m]     d [m]    alpha [rad]
       1      q1     0         0.1625   pi/2
       2      q2    -0.425     0        0
       3      q3    -0.3922    0        0
       4      q4     0         0.1333   pi/2
       5      q5     0         0.0997  -pi/2
       6      q6     0         0.0996   0
     Joint i rotates about z of DH frame i-1; the origin of joint i+1 is
     Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i), and tool0 is DH frame 6. So forward
     kinematics equals UR's DH product (tested).
     Limits: UR5e technical specification: working range +/-360 deg on every joint, maximum
     speed 180 deg/s on every joint; torques as in Universal Robots' ur_description
     (150, 150, 150, 28, 28, 28 N m). UR's own ROS description limits the elbow to +/-pi for
     self-collision reasons; we keep the data-sheet range.
     Collision shapes: hand-made capsule/cylinder/sphere approximations (not UR's meshes);
     see cases/robots/README.md. -->
<robot name="ur5e">
  <link name="base_link">
    <collision name="base_cylinder">
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.09"/></geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <collision name="shoulder_cylinder">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.15"/></geometry>
    </collision>
  </link>
  <link name="upper_arm_link">
    <collision name="upper_arm_capsule">
      <origin xyz="-0.2125 0 0.138" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.06" length="0.425"/></geometry>
    </collision>
  </link>
  <link name="forearm_link">
    <collision name="forearm_capsule">
      <origin xyz="-0.1961 0 0.007" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.05" length="0.3922"/></geometry>
    </collision>
  </link>
  <link name="wrist_1_link">
    <collision name="wrist_1_sphere">
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <link name="wrist_2_link">
    <collision name="wrist_2_sphere">
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <link name="wrist_3_link">
    <collision name="wrist_3_cylinder">
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
</robot>
