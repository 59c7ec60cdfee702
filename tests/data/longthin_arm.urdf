<?xml version="1.0"?>
<!-- A 7-joint arm with a 0.6 m tool shaft and a 4-5 mm pitch-yaw wrist (from a robustness sweep, 2026-12-24): start: auto on tests/data/longthin_helix_rcm_auto.yaml. -->
<robot name="longthin">
  <link name="base_link"/>
  <link name="a1"/>
  <link name="a2"/>
  <link name="a3"/>
  <link name="a4"/>
  <link name="a5"/>
  <link name="a6"/>
  <link name="a7"/>
  <link name="flange_link"/>
  <link name="interface_link"/>
  <link name="pitch_link"/>
  <link name="yaw_link"/>
  <link name="link_ee"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="a1"/>
    <origin xyz="0.0 0.0 0.1575" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.96" upper="2.96" effort="0" velocity="1.0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="a1"/>
    <child link="a2"/>
    <origin xyz="0.0 0.0 0.2025" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.09" upper="2.09" effort="0" velocity="1.0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="a2"/>
    <child link="a3"/>
    <origin xyz="0.0 0.0 0.2045" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.96" upper="2.96" effort="0" velocity="1.0"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="a3"/>
    <child link="a4"/>
    <origin xyz="0.0 0.0 0.2155" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-2.09" upper="2.09" effort="0" velocity="1.0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="a4"/>
    <child link="a5"/>
    <origin xyz="0.0 0.0 0.1845" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.96" upper="2.96" effort="0" velocity="1.0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="a5"/>
    <child link="a6"/>
    <origin xyz="0.0 0.0 0.2155" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.09" upper="2.09" effort="0" velocity="1.0"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="a6"/>
    <child link="a7"/>
    <origin xyz="0.0 0.0 0.081" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-3.05" upper="3.05" effort="0" velocity="1.0"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="a7"/>
    <child link="flange_link"/>
    <origin xyz="0.0 0.0 0.045" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="adapter" type="fixed">
    <parent link="flange_link"/>
    <child link="interface_link"/>
    <origin xyz="0.0 0.0 0.05" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="joint_pitch" type="revolute">
    <parent link="interface_link"/>
    <child link="pitch_link"/>
    <origin xyz="0.0 0.0 0.6" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-1.4" upper="1.4" effort="0" velocity="1.0"/>
  </joint>
  <joint name="joint_yaw" type="revolute">
    <parent link="pitch_link"/>
    <child link="yaw_link"/>
    <origin xyz="0.0 0.0 0.004" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-1.4" upper="1.4" effort="0" velocity="1.0"/>
  </joint>
  <joint name="ee" type="fixed">
    <parent link="yaw_link"/>
    <child link="link_ee"/>
    <origin xyz="0.0 0.0 0.005" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
