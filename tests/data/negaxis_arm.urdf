<?xml version="1.0"?>
<!-- A 9-joint arm with negative and non-unit joint axes and continuous joints;
     its tool shaft runs from tool_base to pitch_link (distance_constraint_test). -->
<robot name="negaxis">
  <link name="base_link"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="l7"/>
  <link name="tool_base"/>
  <link name="pitch_link"/>
  <link name="yaw_link"/>
  <link name="link_ee"/>
  <joint name="d1" type="continuous">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 -2.5"/>
  </joint>
  <joint name="d2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 -3 0"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="d3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0.3 0.5 -0.8"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="d4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0 0 0.28" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="d5" type="continuous">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 0.2"/>
  </joint>
  <joint name="d6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 -1 1"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="d7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 -7"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="dtool" type="fixed">
    <parent link="l7"/>
    <child link="tool_base"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <joint name="d_pitch" type="revolute">
    <parent link="tool_base"/>
    <child link="pitch_link"/>
    <origin xyz="0 0 0.24" rpy="0 0 0"/>
    <axis xyz="-2 0 0"/>
    <limit lower="-1.3" upper="1.3" effort="0" velocity="2.0"/>
  </joint>
  <joint name="d_yaw" type="revolute">
    <parent link="pitch_link"/>
    <child link="yaw_link"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 -0.5 0"/>
    <limit lower="-1.3" upper="1.3" effort="0" velocity="2.0"/>
  </joint>
  <joint name="dee" type="fixed">
    <parent link="yaw_link"/>
    <child link="link_ee"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
  </joint>
</robot>
