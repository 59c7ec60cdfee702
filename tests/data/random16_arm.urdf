<?xml version="1.0"?>
<robot name="r16">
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
  <link name="w3_link"/>
  <link name="w4_link"/>
  <link name="link_ee"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.473914395953" rpy="1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="-0.118642675794 -0.137248305287 0.36171807581" rpy="0 1.57079632679 0"/>
    <axis xyz="0.707106781187 0.707106781187 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.0736547511913 -0.0635608163827 0.281707387427" rpy="0 -1.57079632679 -1.57079632679"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="-0.0379716679771 0.0308239733287 0.106561741618" rpy="0 -1.57079632679 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0.439099090109 -0.0276894752896 0.0421703156715" rpy="1.57079632679 -1.57079632679 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.58456" upper="2.58456" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.0327827215769 -0.0204132907925 0.16606058352" rpy="0 -1.57079632679 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.68439" upper="2.68439" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j7" type="continuous">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="0.186168055684 0.167655714079 0.2788493175" rpy="0 0 1.57079632679"/>
    <axis xyz="0 0 -1"/>
    <limit effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_ins" type="prismatic">
    <parent link="l7"/>
    <child link="ins_link"/>
    <origin xyz="0 0 0.0613675356467" rpy="0 0 0"/>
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
    <origin xyz="0 0 0.316171736491" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw2" type="revolute">
    <parent link="w1_link"/>
    <child link="w2_link"/>
    <origin xyz="0 0 0.0125946076566" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw3" type="revolute">
    <parent link="w2_link"/>
    <child link="w3_link"/>
    <origin xyz="0 0 0.00500387483384" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw4" type="revolute">
    <parent link="w3_link"/>
    <child link="w4_link"/>
    <origin xyz="0 0 0.010583150671" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_ee" type="fixed">
    <parent link="w4_link"/>
    <child link="link_ee"/>
    <origin xyz="0 0 0.0181441000434" rpy="0 0 0"/>
  </joint>
</robot>
