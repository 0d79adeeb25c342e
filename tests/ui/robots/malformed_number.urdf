<?xml version="1.0"?>
<!-- The elbow origin has a malformed number. -->
<robot name="bad_number">
  <link name="base"/>
  <link name="upper"/>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="tool"/>
    <origin xyz="0 0 abc" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
