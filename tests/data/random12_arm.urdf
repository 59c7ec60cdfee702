<?xml version="1.0"?>
<robot name="random12">
  <link name="base_link"/>
  <link name="ins_link"/>
  <link name="interface_link"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="l6"/>
  <link name="l7"/>
  <link name="l8"/>
  <link name="link_ee"/>
  <link name="mount"/>
  <link name="w1_link"/>
  <link name="w2_link"/>
  <link name="w3_link"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="-0.023847 -0.0514751 0.314853" rpy="0 1.5708 -1.5708"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.448" upper="2.86184" effort="1" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.0142846 -0.0300825 0.257661" rpy="0 1.5708 -1.5708"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2.01411" upper="2.39268" effort="1" velocity="2"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="-0.00531477 0.007017 0.18095" rpy="-1.5708 -1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.148352" upper="0.433041" effort="1" velocity="2"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.00173678 -0.0105175 0.327892" rpy="0.4 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.16825" upper="1.86927" effort="1" velocity="2"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="-0.0324344 -0.0432155 0.317741" rpy="1.5708 0.4 1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.27779" upper="2.42844" effort="1" velocity="2"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="-0.0213536 0.0427214 0.247009" rpy="1.5708 1.5708 -1.5708"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.61193" upper="1.46213" effort="1" velocity="2"/>
  </joint>
  <joint name="j7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="-7.11769e-05 -0.0266885 0.199274" rpy="1.5708 0.4 -1.5708"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-1.70366" upper="2.42589" effort="1" velocity="2"/>
  </joint>
  <joint name="j8" type="revolute">
    <parent link="l7"/>
    <child link="l8"/>
    <origin xyz="-0.0189668 -0.0392095 0.330976" rpy="-1.5708 0 0.4"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="0.430493" upper="0.7156" effort="1" velocity="2"/>
  </joint>
  <joint name="jfix" type="fixed">
    <parent link="l8"/>
    <child link="mount"/>
    <origin xyz="0 0 0.0616543" rpy="0 -0.229679 0"/>
  </joint>
  <joint name="j_ins" type="prismatic">
    <parent link="mount"/>
    <child link="ins_link"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0453114" upper="0.079458" effort="1" velocity="1"/>
  </joint>
  <joint name="j_if" type="fixed">
    <parent link="ins_link"/>
    <child link="interface_link"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
  <joint name="jw1" type="revolute">
    <parent link="interface_link"/>
    <child link="w1_link"/>
    <origin xyz="0 0 0.364732" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.776517" upper="0.776517" effort="1" velocity="2"/>
  </joint>
  <joint name="jw2" type="revolute">
    <parent link="w1_link"/>
    <child link="w2_link"/>
    <origin xyz="-0.00890096 0.0126223 0.0127942" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.25828" upper="1.25828" effort="1" velocity="2"/>
  </joint>
  <joint name="jw3" type="revolute">
    <parent link="w2_link"/>
    <child link="w3_link"/>
    <origin xyz="0.00770425 0.0139444 0.00858789" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.780789" upper="0.780789" effort="1" velocity="2"/>
  </joint>
  <joint name="j_ee" type="fixed">
    <parent link="w3_link"/>
    <child link="link_ee"/>
    <origin xyz="0.00328107 0 0.022832" rpy="0 0 0"/>
  </joint>
</robot>
