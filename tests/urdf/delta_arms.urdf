<?xml version="1.0"?>
<!-- Written for the tests: the three arms of the Delta of generated/models/delta.dh (base
     radius 200 mm, upper arms of 300 mm), each a revolute shoulder from the base link to its
     upper arm and a fixed joint to its elbow; the forearms and the platform are not in the
     file (a URDF is a tree), so the declaration closes them with rods. -->
<robot name="delta_arms">
  <link name="base"/>
  <link name="upper1"/>
  <link name="elbow1"/>
  <joint name="t1" type="revolute">
    <parent link="base"/>
    <child link="upper1"/>
    <origin xyz="200.0 0.0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.9" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow1_mount" type="fixed">
    <parent link="upper1"/>
    <child link="elbow1"/>
    <origin xyz="300 0 0" rpy="0 0 0"/>
  </joint>
  <link name="upper2"/>
  <link name="elbow2"/>
  <joint name="t2" type="revolute">
    <parent link="base"/>
    <child link="upper2"/>
    <origin xyz="-99.99999999999996 173.20508075688775 0" rpy="-1.5707963267948966 0 2.0943951023931957"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.9" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow2_mount" type="fixed">
    <parent link="upper2"/>
    <child link="elbow2"/>
    <origin xyz="300 0 0" rpy="0 0 0"/>
  </joint>
  <link name="upper3"/>
  <link name="elbow3"/>
  <joint name="t3" type="revolute">
    <parent link="base"/>
    <child link="upper3"/>
    <origin xyz="-99.99999999999996 -173.20508075688775 0" rpy="-1.5707963267948966 0 -2.0943951023931957"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.9" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow3_mount" type="fixed">
    <parent link="upper3"/>
    <child link="elbow3"/>
    <origin xyz="300 0 0" rpy="0 0 0"/>
  </joint>
</robot>
