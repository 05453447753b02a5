<?xml version="1.0"?>
<!-- Three-link planar arm for afsmc: revolute joints about z, links along x.
     The arm moves in the x-y plane; use gravity (0, -9.81, 0) so the plane is vertical.
     Link data (mass, length, inertia) are tabulated in docs/robot.md. -->
<robot name="planar_3dof">
  <material name="grey"><color rgba="0.55 0.55 0.6 1"/></material>
  <material name="red"><color rgba="0.85 0.2 0.2 1"/></material>
  <material name="green"><color rgba="0.2 0.7 0.3 1"/></material>
  <material name="blue"><color rgba="0.2 0.35 0.85 1"/></material>
  <material name="yellow"><color rgba="0.95 0.8 0.1 1"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 -0.15 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.06"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" velocity="10" effort="25000"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="1.7167" iyz="0" izz="1.7167"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.05" length="1.0"/></geometry>
      <material name="red"/>
    </visual>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" velocity="10" effort="25000"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.83" iyz="0" izz="0.83"/>
    </inertial>
    <visual>
      <origin xyz="0.4 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.045" length="0.8"/></geometry>
      <material name="green"/>
    </visual>
  </link>

  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" velocity="10" effort="25000"/>
  </joint>

  <link name="link3">
    <inertial>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.315" iyz="0" izz="0.315"/>
    </inertial>
    <visual>
      <origin xyz="0.3 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.04" length="0.6"/></geometry>
      <material name="blue"/>
    </visual>
  </link>

  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.6 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tool">
    <visual>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="yellow"/>
    </visual>
  </link>
</robot>
