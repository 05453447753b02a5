<?xml version="1.0"?>
<!-- Every joint type the C generator handles: revolute about an oblique axis, prismatic joints
     on a tilted axis and on z, continuous joints (oblique and about x), a branch, a fixed joint carrying a body (folded into its parent),
     axis-aligned revolute joints, rotated placements and off-diagonal inertias. -->
<robot name="mixed_joints">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0.01 0.02 0.1" rpy="0.1 0.2 0.3"/><mass value="2.0"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0015" izz="0.025"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.0 0.05 0.2" rpy="0 0 0"/><mass value="1.5"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.012" iyz="0.001" izz="0.008"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0.1 0.0 0.0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="bracket">
    <inertial><origin xyz="0.02 0.0 0.03" rpy="0 0 0"/><mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial>
  </link>
  <link name="l4">
    <inertial><origin xyz="0.0 0.0 0.05" rpy="0 0 0"/><mass value="0.6"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="l5">
    <inertial><origin xyz="0.03 0.01 0.02" rpy="0 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0006" ixy="0.0001" ixz="0" iyy="0.0005" iyz="0" izz="0.0004"/></inertial>
  </link>
  <link name="l6">
    <inertial><origin xyz="0 0 0.01" rpy="0 0 0"/><mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="plunger" type="prismatic">
    <parent link="l5"/><child link="l6"/><origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.05" effort="30" velocity="0.5"/>
  </joint>
  <joint name="base_spin" type="continuous">
    <parent link="l1"/><child link="side"/><origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/><limit effort="5" velocity="4"/>
  </joint>
  <link name="side">
    <inertial><origin xyz="0 0.02 0" rpy="0 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/></inertial>
  </link>
  <joint name="oblique" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0.3 -0.4 0.866"/><limit lower="-3" upper="3" effort="80" velocity="3"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l1"/><child link="l2"/><origin xyz="0.05 0.0 0.3" rpy="1.5707963267948966 0 0.4"/>
    <axis xyz="0.6 0.0 0.8"/><limit lower="-0.2" upper="0.2" effort="200" velocity="1"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="l2"/><child link="l3"/><origin xyz="0 0.1 0.3" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0.6 0.8"/><limit effort="40" velocity="4"/>
  </joint>
  <joint name="mount" type="fixed">
    <parent link="l3"/><child link="bracket"/><origin xyz="0.2 0 0" rpy="0.3 0 0"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="bracket"/><child link="l4"/><origin xyz="0.05 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="20" velocity="5"/>
  </joint>
  <joint name="tip" type="revolute">
    <parent link="l4"/><child link="l5"/><origin xyz="0 0 0.1" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="-1 0 0"/><limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
</robot>
