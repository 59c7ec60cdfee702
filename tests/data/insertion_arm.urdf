<?xml version="1.0"?>
<!-- Test input (HostileInputs.AStepThatClosesTheShaftIsHalvedBack): a 7-joint
     arm with a tool whose insertion joint lies between the shaft links
     interface_link and ins_link and meets its lower limit where they
     coincide (the RCM is undefined there), then a pitch-yaw wrist. -->
<robot name="insertion_arm">
  <link name="base_link"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/><link name="l6"/>
  <link name="l7"/><link name="interface_link"/><link name="ins_link"/><link name="pitch_link"/><link name="yaw_link"/><link name="link_ee"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="0" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="0" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="0" velocity="2"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="0" velocity="2"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="0" velocity="2"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="0" velocity="2"/></joint>
  <joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="0" velocity="2"/></joint>
  <joint name="j_interface" type="fixed"><parent link="l7"/><child link="interface_link"/>
    <origin xyz="0 0 0.05"/></joint>
  <joint name="j_insert" type="prismatic"><parent link="interface_link"/><child link="ins_link"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="0" upper="0.3" effort="0" velocity="0.5"/></joint>
  <joint name="j_pitch" type="revolute"><parent link="ins_link"/><child link="pitch_link"/>
    <origin xyz="0 0 0.05"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="0" velocity="5"/></joint>
  <joint name="j_yaw" type="revolute"><parent link="pitch_link"/><child link="yaw_link"/>
    <origin xyz="0 0 0.01"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="0" velocity="5"/></joint>
  <joint name="j_ee" type="fixed"><parent link="yaw_link"/><child link="link_ee"/>
    <origin xyz="0 0 0.015"/></joint>
</robot>
