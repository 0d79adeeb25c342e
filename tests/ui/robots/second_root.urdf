<?xml version="1.0"?>
<!-- "floating" is attached to nothing: a second root. -->
<robot name="second_root">
  <link name="base"/>
  <link name="tool"/>
  <link name="floating"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="tool"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
