<?xml version="1.0"?>
<robot name="r11">
  <link name="base_link"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="l7"/>
  <link name="interface_link"/>
  <link name="w1_link"/>
  <link name="w2_link"/>
  <link name="w3_link"/>
  <link name="link_ee"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 1.26007329851" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.121217414512 -0.363823191974 0.907405469212" rpy="1.57079632679 0 -1.57079632679"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2.51622" upper="2.51622" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.206978434857 0.0134453079297 1.28434400171" rpy="0 1.57079632679 0"/>
    <axis xyz="-0.707106781187 0 0.707106781187"/>
    <limit lower="-2.17165" upper="2.17165" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.197051542983 0.367746170104 0.881396811632" rpy="-1.57079632679 -1.57079632679 -1.57079632679"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.31717" upper="2.31717" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0.504635063208 0.348965265998 -0.0427508547209" rpy="1.57079632679 1.57079632679 -1.57079632679"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.89522" upper="2.89522" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.0104387954596 -0.0559695361526 0.371270851498" rpy="1.57079632679 1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.51455" upper="2.51455" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="0.895547549541 -0.0924991443675 0.105784321794" rpy="1.57079632679 0 -1.57079632679"/>
    <axis xyz="0 0.707106781187 -0.707106781187"/>
    <limit lower="-2.09537" upper="2.09537" effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_interface" type="fixed">
    <parent link="l7"/>
    <child link="interface_link"/>
    <origin xyz="0 0 0.227145803518" rpy="0 0 0"/>
  </joint>
  <joint name="jw1" type="revolute">
    <parent link="interface_link"/>
    <child link="w1_link"/>
    <origin xyz="0 0 0.891019616817" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw2" type="revolute">
    <parent link="w1_link"/>
    <child link="w2_link"/>
    <origin xyz="0 0 0.0275212456764" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="2.0"/>
  </joint>
  <joint name="jw3" type="continuous">
    <parent link="w2_link"/>
    <child link="w3_link"/>
    <origin xyz="0 0 0.0430309201286" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="2.0"/>
  </joint>
  <joint name="j_ee" type="fixed">
    <parent link="w3_link"/>
    <child link="link_ee"/>
    <origin xyz="0 0 0.0423335072786" rpy="0 0 0"/>
  </joint>
</robot>
