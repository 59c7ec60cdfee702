<?xml version="1.0"?>
<robot name="r06">
  <link name="base_link"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="l7"/>
  <link name="ins_link"/>
  <link name="interface_link"/>
  <link name="w1_link"/>
  <link name="w2_link"/>
  <link name="link_ee"/>
  <joint name="j1" type="continuous">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.251182373669" rpy="0 0 -1.57079632679"/>
    <axis xyz="0 -1 0"/>
    <limit effort="10" velocity="2.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.0138535357592 -0.0207210185446 0.22152501287" rpy="0 0 1.57079632679"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="-0.040077230338 0.040320218598 0.36360387503" rpy="-1.57079632679 0 -1.57079632679"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.26763" upper="2.26763" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="-0.106481619047 0.480495775886 0.0031479576444" rpy="0 -1.57079632679 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.2034" upper="2.2034" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0.203653608978 0.0936488178418 0.0569680322723" rpy="-1.57079632679 0 0"/>
    <axis xyz="0.57735026919 -0.57735026919 0.57735026919"/>
    <limit lower="-2.80022" upper="2.80022" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.412357899496 -0.1842345116 0.11986720516" rpy="0 -1.57079632679 -1.57079632679"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6023" upper="2.6023" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="-0.0566536605776 0.0681297078759 0.350986272712" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.12961" upper="2.12961" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_ins" type="prismatic">
    <parent link="l7"/>
    <child link="ins_link"/>
    <origin xyz="0 0 0.0594161500317" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.1" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_interface" type="fixed">
    <parent link="ins_link"/>
    <child link="interface_link"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
  <joint name="jw1" type="revolute">
    <parent link="interface_link"/>
    <child link="w1_link"/>
    <origin xyz="0 0 0.321593896635" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw2" type="revolute">
    <parent link="w1_link"/>
    <child link="w2_link"/>
    <origin xyz="0 0 0.0053930257689" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_ee" type="fixed">
    <parent link="w2_link"/>
    <child link="link_ee"/>
    <origin xyz="0 0 0.0145481022497" rpy="0 0 0"/>
  </joint>
</robot>
