<?xml version="1.0"?>
<!-- A 9-joint arm whose every axis is oblique and every origin rotated (from a robustness sweep, 2026-12-24): tests/data/oblique_lissajous_rcm.yaml. -->
<robot name="oblique">
  <link name="base_link"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="l7"/>
  <link name="interface_link"/>
  <link name="pitch_link"/>
  <link name="yaw_link"/>
  <link name="link_ee"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0.01 -0.02 0.18" rpy="0.1 -0.05 0.2"/>
    <axis xyz="0.3 0.4 0.866"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="1.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.0 0.05 0.05" rpy="-1.2 0.1 0.0"/>
    <axis xyz="0.1 0.2 0.97"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="1.0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.02 0.0 0.35" rpy="1.3 0.2 -0.3"/>
    <axis xyz="-0.5 0.1 0.86"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="1.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.0 -0.03 0.3" rpy="0.5 -1.0 0.4"/>
    <axis xyz="0.7 -0.7 0.14"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="1.0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0.01 0.01 0.25" rpy="-0.4 0.3 1.1"/>
    <axis xyz="0.0 0.6 0.8"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="1.0"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.0 0.02 0.08" rpy="1.0 0.0 -0.6"/>
    <axis xyz="0.3 -0.9 0.3"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="1.0"/>
  </joint>
  <joint name="j7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="0.0 0.0 0.06" rpy="-0.7 0.5 0.0"/>
    <axis xyz="0.2 0.3 -0.93"/>
    <limit lower="-2.8" upper="2.8" effort="0" velocity="1.0"/>
  </joint>
  <joint name="f_if" type="fixed">
    <parent link="l7"/>
    <child link="interface_link"/>
    <origin xyz="0.0 0.0 0.04" rpy="0.3 0.2 0.1"/>
  </joint>
  <joint name="j8" type="revolute">
    <parent link="interface_link"/>
    <child link="pitch_link"/>
    <origin xyz="0.0 0.0 0.28" rpy="0.0 0.0 0.4"/>
    <axis xyz="0.3 0.4 0.866"/>
    <limit lower="-1.3" upper="1.3" effort="0" velocity="1.0"/>
  </joint>
  <joint name="j9" type="revolute">
    <parent link="pitch_link"/>
    <child link="yaw_link"/>
    <origin xyz="0.0 0.002 0.012" rpy="0.2 0.0 0.0"/>
    <axis xyz="0.9 0.1 -0.1"/>
    <limit lower="-1.3" upper="1.3" effort="0" velocity="1.0"/>
  </joint>
  <joint name="f_ee" type="fixed">
    <parent link="yaw_link"/>
    <child link="link_ee"/>
    <origin xyz="0.003 0.0 0.02" rpy="0.1 0.2 0.3"/>
  </joint>
</robot>
