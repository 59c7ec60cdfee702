<?xml version="1.0"?>
<!-- A 20 cm desktop arm of 9 joints whose tool shaft runs from tool_base to
     pitch_link (distance_constraint_test, tests/data/desk20_segment_plane.yaml). -->
<robot name="desk20">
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
  <joint name="e1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="e2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.02" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="0" velocity="2.0"/>
  </joint>
  <joint name="e3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 0.06 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="e4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0 0 0.02" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="0" velocity="2.0"/>
  </joint>
  <joint name="e5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0 0.06 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="e6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0 0 0.015" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="0" velocity="2.0"/>
  </joint>
  <joint name="e7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="0 0.015 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="2.0"/>
  </joint>
  <joint name="etool" type="fixed">
    <parent link="l7"/>
    <child link="tool_base"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
  </joint>
  <joint name="e_pitch" type="revolute">
    <parent link="tool_base"/>
    <child link="pitch_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.3" upper="1.3" effort="0" velocity="2.0"/>
  </joint>
  <joint name="e_yaw" type="revolute">
    <parent link="pitch_link"/>
    <child link="yaw_link"/>
    <origin xyz="0 0 0.004" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="1.3" effort="0" velocity="2.0"/>
  </joint>
  <joint name="eee" type="fixed">
    <parent link="yaw_link"/>
    <child link="link_ee"/>
    <origin xyz="0 0 0.005" rpy="0 0 0"/>
  </joint>
</robot>
