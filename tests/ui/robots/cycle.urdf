<?xml version="1.0"?>
<!-- "a" and "b" are each other's child: a cycle beside the tree rooted at "base". -->
<robot name="cycle">
  <link name="base"/>
  <link name="tool"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="tool"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="b"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
