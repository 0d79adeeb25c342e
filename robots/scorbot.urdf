<?xml version="1.0"?>
<!--
  Scorbot ER VII, positional part (joints 1-3), the robot of scorbot.toml written as URDF.
  Source of the numbers: van Dijk (2006), thesis Table 6.3 (standard DH):
    a = 0.05, 0.3, 0.25; d = 0.3585, -0.037, 0; alpha = -pi/2, 0, 0.
  Construction: standard DH A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Joint i's <origin> holds
  the constant part Tz(d) Tx(a) Rx(alpha) of DH link i-1 (xyz = "a 0 d", rpy = "alpha 0 0"), its
  axis is z; the fixed joint link3 -> tool holds DH link 3's constant part, so the forward
  kinematics to link "tool" equal the DH forward kinematics of scorbot.toml.
  Limits: ILLUSTRATIVE, the same as scorbot.toml (base continuous, shoulder -2.2..0.6 rad,
  elbow -2.7..2.7 rad, 1.5 rad/s); effort = the 10 N m torque saturation of the thesis
  simulations (Section 6.3). Inertials: ILLUSTRATIVE masses and solid-cylinder tensors (not the
  Constantinescu (2000) dynamic model used in the thesis).
  At q = 0 the tool is at (0.6, -0.037, 0.3585) m.
-->
<robot name="scorbot_er_vii">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.025 0 0.2" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0369306" ixy="0" ixz="0" iyy="0.0369306" iyz="0" izz="0.0096"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.15 0 -0.037" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01975" iyz="0" izz="0.01975"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.000675" ixy="0" ixz="0" iyy="0.00815" iyz="0" izz="0.00815"/>
    </inertial>
  </link>
  <link name="tool"/>
  <!-- joint 1 sits on the base frame -->
  <joint name="q1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="1.5"/>
  </joint>
  <!-- Tz(d1) Tx(a1) Rx(alpha1) of DH link 1, then Rz(q2) -->
  <joint name="q2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.05 0 0.3585" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="0.6" effort="10" velocity="1.5"/>
  </joint>
  <!-- Tz(d2) Tx(a2) Rx(alpha2) of DH link 2, then Rz(q3) -->
  <joint name="q3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.3 0 -0.037" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7" upper="2.7" effort="10" velocity="1.5"/>
  </joint>
  <!-- Tz(d3) Tx(a3) Rx(alpha3) of the last DH link -->
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
</robot>
