<?xml version="1.0"?>
<robot name="rnd3">
  <link name="base_link"/>
  <link name="ins_link"/>
  <link name="interface_link"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="link_ee"/>
  <link name="mount"/>
  <link name="w1_link"/>
  <link name="w2_link"/>
  <link name="w3_link"/>
  <joint name="j1" type="continuous">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="-0.0414351 -0.0263189 0.260255" rpy="-1.5708 1.5708 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="-0.00668731 -0.00209487 0.131948" rpy="-1.5708 -1.5708 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08684" upper="2.27511" effort="1" velocity="2"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="-0.0069372 0.00867986 0.247568" rpy="-1.5708 -1.5708 -1.5708"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.47282" upper="2.54432" effort="1" velocity="2"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="-0.0207279 -0.049851 0.294692" rpy="-1.5708 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.83757" upper="2.37774" effort="1" velocity="2"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="-0.00286903 0.0273277 0.106069" rpy="0 -1.5708 1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.63628" upper="2.49075" effort="1" velocity="2"/>
  </joint>
  <joint name="jfix" type="fixed">
    <parent link="l5"/>
    <child link="mount"/>
    <origin xyz="0 0 0.05" rpy="0 0.3 0"/>
  </joint>
  <joint name="j_ins" type="prismatic">
    <parent link="mount"/>
    <child link="ins_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <joint name="j_if" type="fixed">
    <parent link="ins_link"/>
    <child link="interface_link"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
  <joint name="jw1" type="revolute">
    <parent link="interface_link"/>
    <child link="w1_link"/>
    <origin xyz="0 0 0.38972" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.3" upper="1.3" effort="1" velocity="2"/>
  </joint>
  <joint name="jw2" type="revolute">
    <parent link="w1_link"/>
    <child link="w2_link"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.3" upper="1.3" effort="1" velocity="2"/>
  </joint>
  <joint name="jw3" type="revolute">
    <parent link="w2_link"/>
    <child link="w3_link"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="1" velocity="2"/>
  </joint>
  <joint name="j_ee" type="fixed">
    <parent link="w3_link"/>
    <child link="link_ee"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
  </joint>
</robot>
