<?xml version="1.0"?>
<!--
  A small test robot for the dynamics reference (dynamics/tests/data/pinocchio_reference.py):
  four joints with unaligned axes (a revolute joint about (0.6, 0, 0.8), a prismatic joint
  along (0, 0.8, 0.6)), rotated joint origins, inertial frames with non-zero rpy, full
  (off-diagonal) inertia tensors, and a link behind a fixed joint that carries mass (merged into
  its parent body). Not a real robot: the numbers are chosen to exercise every term.
-->
<robot name="twisted4">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <link name="l1">
    <inertial>
      <origin xyz="0.02 -0.01 0.12" rpy="0.3 -0.2 0.5"/>
      <mass value="2.2"/>
      <inertia ixx="0.011" ixy="0.001" ixz="-0.0005" iyy="0.012" iyz="0.0008" izz="0.006"/>
    </inertial>
  </link>
  <link name="l2">
    <inertial>
      <origin xyz="0.15 0.02 -0.03" rpy="-0.4 0.1 1.2"/>
      <mass value="1.7"/>
      <inertia ixx="0.004" ixy="-0.0007" ixz="0.0003" iyy="0.021" iyz="0.0002" izz="0.019"/>
    </inertial>
  </link>
  <link name="l2_cover">
    <inertial>
      <origin xyz="0.05 0.0 0.02" rpy="0.7 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0006" ixy="0.0001" ixz="0" iyy="0.0009" iyz="0" izz="0.0011"/>
    </inertial>
  </link>
  <link name="l3">
    <inertial>
      <origin xyz="0.0 0.03 0.08" rpy="0.2 0.3 -0.1"/>
      <mass value="0.9"/>
      <inertia ixx="0.0025" ixy="0.0002" ixz="0.0001" iyy="0.0022" iyz="-0.0003" izz="0.0009"/>
    </inertial>
  </link>
  <link name="l4">
    <inertial>
      <origin xyz="0.04 -0.02 0.01" rpy="1.0 -0.5 0.25"/>
      <mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0.00005" ixz="-0.00003" iyy="0.0006" iyz="0.00002" izz="0.0005"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.03 0.01 0.25" rpy="1.2 0.1 -0.2"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="cover" type="fixed">
    <parent link="l2"/>
    <child link="l2_cover"/>
    <origin xyz="0.1 0.02 0.0" rpy="0 0.4 0"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2_cover"/>
    <child link="l3"/>
    <origin xyz="0.2 0 0.01" rpy="0 -0.3 0"/>
    <axis xyz="0 0.8 0.6"/>
    <limit lower="-0.2" upper="0.2" effort="50" velocity="1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0 0.05 0.15" rpy="-0.5 0 0.9"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="l4"/>
    <child link="tip"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
</robot>
