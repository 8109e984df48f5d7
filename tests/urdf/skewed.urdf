<?xml version="1.0"?>
<!-- Written for the tests: a non-axis-aligned axis (0 0.6 0.8), a general one (1 2 2),
     rpy offsets that are no multiple of pi/12, a prismatic joint along -x, a continuous
     joint, a fixed joint between them, and a branch that is not on the chain. -->
<robot name="skewed">
  <link name="world"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <link name="e"/>
  <link name="tip"/>
  <link name="elsewhere"/>
  <joint name="j1" type="revolute">
    <parent link="world"/>
    <child link="a"/>
    <origin xyz="0.1 0 0.3" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <joint name="j2-slide" type="prismatic">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0.2 0" rpy="0 0 0.7"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="bolt" type="fixed">
    <parent link="b"/>
    <child link="c"/>
    <origin xyz="0 0 0.05" rpy="0.25 0 0"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="c"/>
    <child link="d"/>
    <origin xyz="0.3 0 0" rpy="0 0.4 0"/>
    <axis xyz="1 2 2"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="d"/>
    <child link="e"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="e"/>
    <child link="tip"/>
    <origin xyz="0.05 0.01 0.1" rpy="0 0.3 0"/>
  </joint>
  <joint name="side" type="revolute">
    <parent link="a"/>
    <child link="elsewhere"/>
    <origin xyz="1 1 1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
