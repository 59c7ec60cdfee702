<?xml version="1.0"?>
<!-- Test input (IkCommand.ASeedWhereTheShaftVanishes, python
     test_seed_where_the_shaft_vanishes): a prismatic joint between the shaft
     links a and b whose origin makes them coincide at 0, so the shaft line is
     defined at the nominal configuration (0.1) but not at a seed with insert = 0. -->
<robot name="insertion">
  <link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="0" velocity="1"/></joint>
  <joint name="insert" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.2" effort="0" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="tip"/>
    <origin xyz="0 0 0.1"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="0" velocity="1"/></joint>
</robot>
