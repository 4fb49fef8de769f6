<?xml version="1.0"?>
<robot name="hostile_arm">
  <link name="base_link">
    <collision><origin xyz="0.25 0 0" rpy="0 0 0"/><geometry><box size="0.5 0.1 0.1"/></geometry></collision>
  </link>
  <link name="a">
    <collision><origin xyz="0.25 0 0" rpy="0 0 0"/><geometry><box size="0.5 0.1 0.1"/></geometry></collision>
  </link>
  <link name="b">
    <collision><origin xyz="0.25 0 0" rpy="0 0 0"/><geometry><box size="0.5 0.1 0.1"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="j_base" type="revolute">
    <parent link="base_link"/>
    <child link="a"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1.0"/>
  </joint>
  <joint name="j_ab" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1.0"/>
  </joint>
  <joint name="j_ba" type="revolute">
    <parent link="b"/>
    <child link="a"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1.0"/>
  </joint>
  <joint name="j_tool" type="fixed">
    <parent link="b"/>
    <child link="tool"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>
</robot>
