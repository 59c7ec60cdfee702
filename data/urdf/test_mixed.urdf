<?xml version="1.0"?>
<!--
  test_mixed: an invented chain for rcmik's kinematics tests (not a real robot).
  It exercises what KC-1 / KC-2 do not: prismatic joints, a continuous joint
  without <limit> (velocity limit +inf), axes other than z (non-unit "0 2 0",
  negative, oblique), rotated fixed joints, a URDF root ("world") above the
  chain base ("base"), and a side branch (side_link, side_tip) off the chain.

  Chain base -> tip, movable joints in order:
    j1_rev_x (revolute, x), j2_pri_y (prismatic, "0 2 0"),
    j3_cont (continuous, oblique), j4_rev_oblique (revolute, "1 1 1"),
    j5_pri_oblique (prismatic, "-1 0 0.5"), j6_rev_negz (revolute, "0 0 -1").
  Fixed joints on the chain: mount_joint, l3_offset_joint, tip_joint.

  pi is written as the exact double 3.141592653589793, pi/2 as
  1.5707963267948966. Units: metres, radians, m/s, rad/s. effort="0" is a
  placeholder: rcmik does not model joint torques.
-->
<robot name="test_mixed">
  <link name="world"/>
  <link name="base"/>
  <link name="mount"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l3_offset"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="tip"/>
  <link name="side_link"/>
  <link name="side_tip"/>

  <!-- Above the chain base: not part of a base -> tip chain. -->
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="1.0 -2.0 0.5" rpy="0.4 0.0 -1.1"/>
  </joint>

  <!-- Rotated fixed joint, all three rpy angles non-zero. -->
  <joint name="mount_joint" type="fixed">
    <parent link="base"/>
    <child link="mount"/>
    <origin xyz="0.1 0.0 0.05" rpy="0.1 0.2 0.3"/>
  </joint>

  <joint name="j1_rev_x" type="revolute">
    <parent link="mount"/>
    <child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0" upper="2.5" effort="0" velocity="1.5"/>
  </joint>

  <!-- Non-unit axis: the URDF axis is a direction; it is normalised to (0 1 0). -->
  <joint name="j2_pri_y" type="prismatic">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.05 0.1 0.0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 2 0"/>
    <limit lower="-0.1" upper="0.2" effort="0" velocity="0.25"/>
  </joint>

  <!-- Continuous, oblique axis, no <limit>: limits -+inf, velocity +inf. -->
  <joint name="j3_cont" type="continuous">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.0 0.15 -0.03" rpy="-0.7 0.25 3.141592653589793"/>
    <axis xyz="0.3 -0.5 0.8"/>
  </joint>

  <!-- Rotated fixed joint in the middle of the chain. -->
  <joint name="l3_offset_joint" type="fixed">
    <parent link="l3"/>
    <child link="l3_offset"/>
    <origin xyz="0.02 -0.04 0.12" rpy="1.0 -0.5 2.0"/>
  </joint>

  <joint name="j4_rev_oblique" type="revolute">
    <parent link="l3_offset"/>
    <child link="l4"/>
    <origin xyz="0.1 0.0 0.0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="1 1 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="0" velocity="2.0"/>
  </joint>

  <joint name="j5_pri_oblique" type="prismatic">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0.0 -0.08 0.06" rpy="0.3 0.0 -0.6"/>
    <axis xyz="-1 0 0.5"/>
    <limit lower="0.0" upper="0.15" effort="0" velocity="0.1"/>
  </joint>

  <joint name="j6_rev_negz" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.07 0.02 0.0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.0" upper="1.0" effort="0" velocity="3.0"/>
  </joint>

  <joint name="tip_joint" type="fixed">
    <parent link="l6"/>
    <child link="tip"/>
    <origin xyz="0.0 0.0 0.09" rpy="-1.5707963267948966 0.0 0.8"/>
  </joint>

  <!-- Side branch off l3: not on the base -> tip chain. -->
  <joint name="side_joint" type="revolute">
    <parent link="l3"/>
    <child link="side_link"/>
    <origin xyz="0.0 0.3 0.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="0" velocity="1.0"/>
  </joint>
  <joint name="side_tip_joint" type="fixed">
    <parent link="side_link"/>
    <child link="side_tip"/>
    <origin xyz="0.0 0.0 0.1" rpy="0 0 0"/>
  </joint>
</robot>
