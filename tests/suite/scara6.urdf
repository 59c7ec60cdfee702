<?xml version="1.0"?>
<!-- A 6-joint SCARA-like chain with a tilted 2-DOF tool (tests/suite/suite_test.cc:
     RCM + pose are 8 equality rows, more than nlopt takes on 6 joints). -->
<robot name="scara">
  <link name="base_link"/>
  <link name="sl1"/>
  <link name="sl2"/>
  <link name="sl3"/>
  <link name="sl4"/>
  <link name="interface_link"/>
  <link name="pitch_link"/>
  <link name="yaw_link"/>
  <link name="tool_tip"/>
  <joint name="s1" type="revolute">
    <parent link="base_link"/>
    <child link="sl1"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="0" velocity="2.0"/>
  </joint>
  <joint name="s2" type="revolute">
    <parent link="sl1"/>
    <child link="sl2"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="0" velocity="2.0"/>
  </joint>
  <joint name="s3" type="prismatic">
    <parent link="sl2"/>
    <child link="sl3"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.0" effort="0" velocity="0.5"/>
  </joint>
  <joint name="s4" type="revolute">
    <parent link="sl3"/>
    <child link="sl4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="0" velocity="2.0"/>
  </joint>
  <joint name="tilt" type="fixed">
    <parent link="sl4"/>
    <child link="interface_link"/>
    <origin xyz="0.0 0 -0.05" rpy="0 2.6 0"/>
  </joint>
  <joint name="sp" type="revolute">
    <parent link="interface_link"/>
    <child link="pitch_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="0" velocity="2.0"/>
  </joint>
  <joint name="sy" type="revolute">
    <parent link="pitch_link"/>
    <child link="yaw_link"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="0" velocity="2.0"/>
  </joint>
  <joint name="stip" type="fixed">
    <parent link="yaw_link"/>
    <child link="tool_tip"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
  </joint>
</robot>
