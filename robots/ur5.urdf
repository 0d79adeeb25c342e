<?xml version="1.0"?>
<!--
  Universal Robots UR5 (CB-series), written from its published standard DH parameters
  (Universal Robots, "DH parameters for calculations of kinematics and dynamics"):
    d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823,
    alpha1 = pi/2, alpha4 = pi/2, alpha5 = -pi/2, all other a, d, alpha, theta = 0.
  Construction: standard DH A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Joint i's <origin> holds
  the constant part Tz(d) Tx(a) Rx(alpha) of DH link i-1 (xyz = "a 0 d", rpy = "alpha 0 0"), its
  axis is z; the fixed joint wrist_3_link -> tool0 holds DH link 6's constant part. So each URDF
  link frame is the DH frame i-1 turned by q_i, and tool0 is DH frame 6: the same kinematics as
  ur5.toml. (This is NOT the frame layout of the ROS ur_description UR5, whose base_link is turned
  by pi about z and whose link frames differ; only the tool0 pose up to a fixed base turn agrees.)
  Limits as in the UR5 URDF (effort 150 / 28 N m, velocity 3.15 / 3.2 rad/s).
  Inertials: published UR5 link masses (base 4.0, then 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg)
  and centres of mass (published in the DH frames, here moved into the URDF link frames); the
  inertia tensors are solid-cylinder approximations (ILLUSTRATIVE).
  At q = 0, tool0 is at (-0.81725, -0.19145, -0.005491) m with rotation Rx(pi/2).
-->
<robot name="ur5">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.00443333" ixy="0" ixz="0" iyy="0.00443333" iyz="0" izz="0.0072"/>
    </inertial>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.063549" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>
    </inertial>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.0151074" ixy="0" ixz="0" iyy="0.133886" iyz="0" izz="0.133886"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.24225 0 0.0265" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.00284375" ixy="0" ixz="0" iyy="0.0305912" iyz="0" izz="0.0305912"/>
    </inertial>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.10735" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.00207992" ixy="0" ixz="0" iyy="0.00207992" iyz="0" izz="0.00123424"/>
    </inertial>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.09285" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.00207992" ixy="0" ixz="0" iyy="0.00207992" iyz="0" izz="0.00123424"/>
    </inertial>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.081141" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="8.46959e-05" ixy="0" ixz="0" iyy="8.46959e-05" iyz="0" izz="0.000132117"/>
    </inertial>
  </link>
  <link name="tool0"/>
  <!-- joint 1 sits on the base frame -->
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <!-- Tz(d1) Tx(a1) Rx(alpha1) of DH link 1, then Rz(q2) -->
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <!-- Tz(d2) Tx(a2) Rx(alpha2) of DH link 2, then Rz(q3) -->
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <!-- Tz(d3) Tx(a3) Rx(alpha3) of DH link 3, then Rz(q4) -->
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <!-- Tz(d4) Tx(a4) Rx(alpha4) of DH link 4, then Rz(q5) -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <!-- Tz(d5) Tx(a5) Rx(alpha5) of DH link 5, then Rz(q6) -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <!-- Tz(d6) Tx(a6) Rx(alpha6) of the last DH link -->
  <joint name="wrist_3_tool0_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
</robot>
