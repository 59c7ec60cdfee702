<?xml version="1.0"?>
<!-- Three revolute joints (z, y, y), 0.3 m links: a position can be reached, most orientations cannot (from a sweep of the start search, 2026-12-24): tests/data/three_joint_position_helix.yaml. -->
<robot name="t">
<link name="base"/>
<link name="l1"/>
<link name="l2"/>
<link name="l3"/>
<link name="tip"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
<joint name="jt" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0 0 0.3" rpy="0 0 0"/></joint>
</robot>
