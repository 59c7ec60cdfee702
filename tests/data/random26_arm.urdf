<?xml version="1.0"?>
<robot name="r26">
  <link name="base_link"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="interface_link"/>
  <link name="w1_link"/>
  <link name="w2_link"/>
  <link name="w3_link"/>
  <link name="link_ee"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.401562646014" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.45574" upper="2.45574" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.0927165563211 0.149840001728 0.345242604729" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09339" upper="2.09339" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.454323575411 0.0387500914442 0.000658715603299" rpy="0 0 -1.57079632679"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.85743" upper="2.85743" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.0295974773707 0.00132694313101 0.115463140672" rpy="-1.57079632679 1.57079632679 0"/>
    <axis xyz="0 0.707106781187 -0.707106781187"/>
    <limit lower="-0.751823" upper="0.751823" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="-0.0944888734664 0.113542277419 0.344477883917" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.589183" upper="0.589183" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.006387875671 0.019114756741 0.159966043353" rpy="0 0 -1.57079632679"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.801686" upper="0.801686" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_interface" type="fixed">
    <parent link="l6"/>
    <child link="interface_link"/>
    <origin xyz="0 0 0.092054128207" rpy="0 0 0"/>
  </joint>
  <joint name="jw1" type="revolute">
    <parent link="interface_link"/>
    <child link="w1_link"/>
    <origin xyz="0 0 0.368305693805" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.26122" upper="1.26122" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw2" type="revolute">
    <parent link="w1_link"/>
    <child link="w2_link"/>
    <origin xyz="0 0 0.0102005240008" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw3" type="revolute">
    <parent link="w2_link"/>
    <child link="w3_link"/>
    <origin xyz="0 0 0.0132724953214" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.46339" upper="1.46339" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_ee" type="fixed">
    <parent link="w3_link"/>
    <child link="link_ee"/>
    <origin xyz="0 0 0.018318130943" rpy="0 0 0"/>
  </joint>
</robot>
