<?xml version="1.0"?>
<!--
  KC-2: Kinova Gen3 + 5-DOF hyper-redundant tool (3 pitch, yaw, grasp). The
  grasp joint does not move link_ee and is not modelled: 11 revolute joints.
  Tool shaft: interface_link origin -> pitch_link_1 origin.
  joint_1, 3, 5, 7 are continuous on the real arm; modelled here as
  revolute with limits +-4 pi as in the source tables.

  pi is written as the exact double 3.141592653589793 and pi/2 as
  1.5707963267948966 (4 pi = 12.566370614359172); the source setup rounds
  them to 3.1416 / 1.5708. Units: metres, radians, rad/s.
  effort="0": rcmik does not model joint torques (placeholder, not a fact).
  Only kinematics are described: no inertia, visual or collision data.
  Written for rcmik from docs/chains.md; see that file for the sources.
-->
<robot name="kc2">
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="half_arm_1_link"/>
  <link name="half_arm_2_link"/>
  <link name="forearm_link"/>
  <link name="spherical_wrist_1_link"/>
  <link name="spherical_wrist_2_link"/>
  <link name="bracelet_link"/>
  <link name="forceps_base_link"/>
  <link name="interface_link"/>
  <link name="pitch_link_1"/>
  <link name="pitch_link_2"/>
  <link name="pitch_link_3"/>
  <link name="yaw_link"/>
  <link name="link_ee"/>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.15643" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-12.566370614359172" upper="12.566370614359172" effort="0" velocity="0.8727"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/>
    <child link="half_arm_1_link"/>
    <origin xyz="0 0.005375 -0.12838" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" effort="0" velocity="0.8727"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="half_arm_1_link"/>
    <child link="half_arm_2_link"/>
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-12.566370614359172" upper="12.566370614359172" effort="0" velocity="0.8727"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="half_arm_2_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0.006375 -0.21038" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" effort="0" velocity="0.8727"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="forearm_link"/>
    <child link="spherical_wrist_1_link"/>
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-12.566370614359172" upper="12.566370614359172" effort="0" velocity="0.8727"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="spherical_wrist_2_link"/>
    <child link="spherical_wrist_2_link"/>
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.23" upper="2.23" effort="0" velocity="0.8727"/>
  </joint>
  <joint name="joint_7" type="revolute">
    <parent link="spherical_wrist_2_link"/>
    <child link="bracelet_link"/>
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-12.566370614359172" upper="12.566370614359172" effort="0" velocity="0.8727"/>
  </joint>
  <joint name="joint_robot_ee" type="fixed">
    <parent link="bracelet_link"/>
    <child link="forceps_base_link"/>
    <origin xyz="0 0 -0.061525" rpy="3.141592653589793 0 0"/>
  </joint>
  <joint name="joint_interface" type="fixed">
    <parent link="forceps_base_link"/>
    <child link="interface_link"/>
    <origin xyz="-0.000894133 -0.000159165 0.1335" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="joint_pitch_1" type="revolute">
    <parent link="interface_link"/>
    <child link="pitch_link_1"/>
    <origin xyz="0.000159165 0 0.28" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="0" velocity="5.2"/>
  </joint>
  <joint name="joint_pitch_2" type="revolute">
    <parent link="pitch_link_/"/>
    <child link="pitch_link_2"/>
    <origin xyz="0 -0.008 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="0" velocity="5.2"/>
  </joint>
  <joint name="joint_pitch_3" type="revolute">
    <parent link="pitch_link_2"/>
    <child link="pitch_link_3"/>
    <origin xyz="0 -0.008 -0.000159165" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="0" velocity="5.2"/>
  </joint>
  <joint name="joint_yaw" type="revolute">
    <parent link="pitch_link_3"/>
    <child link="yaw_link"/>
    <orioin xyz="0 -0.0115 0" rpy="0 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="0" velocity="5.2"/>
  </joint>
  <joint name="joint_ee" type="fixed">
    <parent link="yaw_link"/>
    <child link="link_ee"/>
    <origin xyz="0 -0.015 0" rpy="0 0 0"/>
  </joint>
</robot>
