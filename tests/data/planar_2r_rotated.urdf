<?xml version="1.0"?>
<!-- A planar two-link arm of the paper's form written with rotated frames: the base joint's
     frame is yawed, link 1 carries a bracket on a fixed joint (merged into link 1), the
     inertial frames are rotated (non-diagonal tensors in the joint frames) and both centres
     of mass sit off the plane along the axes, which leaves the planar dynamics unchanged.
     The cross-language test (tests/test_urdf_cross.py) reads it on both sides. -->
<robot name="planar_2r_rotated">
  <link name="world"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0.03 0" rpy="0.3 0.2 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.011" iyz="0.0002" izz="0.012"/>
    </inertial>
  </link>
  <link name="bracket">
    <inertial>
      <origin xyz="0.1 0.05 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.18 -0.02 0" rpy="0 0 0.4"/>
      <mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0.0001" iyy="0.006" iyz="0" izz="0.0065"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="continuous">
    <parent link="world"/>
    <child link="link1"/>
    <origin xyz="0.1 0.2 0.5" rpy="0 0 0.7"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="bracket_mount" type="fixed">
    <parent link="link1"/>
    <child link="bracket"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="bracket"/>
    <child link="link2"/>
    <origin xyz="0.35 0.04 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14" upper="3.14" effort="50" velocity="10"/>
  </joint>
  <joint name="tip_mount" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
</robot>
