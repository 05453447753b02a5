<?xml version="1.0" ?>
<robot name="AL5D" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="gray">
    <color rgba="0.8 0.8 0.8 0.9"/>
  </material>
  <material name="black">
    <color rgba="0.3 0.3 0.3 0.9"/>
  </material>

  <link name="base">
    <visual>
      <geometry>
        <mesh filename="package://lynxmotion_al5d_description/meshes/base.stl" scale="0.001 0.001 0.001"/>
      </geometry>
      <origin rpy="0 0 0"/>
      <material name="black"/>
    </visual>
    <inertial>
      <mass value="0.092"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>

  <link name="link1">
    <visual>
      <geometry>
        <mesh filename="package://lynxmotion_al5d_description/meshes/link1.stl" scale="0.001 0.001 0.001"/>
      </geometry>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <material name="black"/>
    </visual>
    <inertial>
      <mass value="0.187"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>

  <link name="link2">
    <visual>
      <geometry>
        <mesh filename="package://lynxmotion_al5d_description/meshes/link2.stl" scale="0.001 0.001 0.001"/>
      </geometry>
      <origin xyz="0 0 0"/>
      <material name="gray"/>
    </visual>
    <inertial>
      <mass value="0.044"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>

  <link name="link3">
    <visual>
      <geometry>
        <mesh filename="package://lynxmotion_al5d_description/meshes/link3.stl" scale="0.001 0.001 0.001"/>
      </geometry>
      <origin rpy="0 0 -0.0427" xyz="0 0 0"/>
      <material name="gray"/>
    </visual>
    <inertial>
      <mass value="0.207"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  
  <link name="link4">
    <visual>
      <geometry>
        <mesh filename="package://lynxmotion_al5d_description/meshes/link4.stl" scale="0.001 0.001 0.001"/>
      </geometry>
      <origin rpy="0 0 1.528096327" xyz="0 0 0"/>
      <material name="black"/>
    </visual>
    <inertial>
      <mass value="0.081"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin rpy="0 3.141592653 0" xyz="0 0 0.06858"/>
    <axis xyz="0 0 1"/>
    <!-- This is descibed in child frame -->
    <limit effort="1000.0" lower="-1.570796325" upper="1.570796325" velocity="0"/>
  </joint>

  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin rpy="0 1.570796325 -1.570796325" xyz="0.002 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- This is descibed in child frame -->
    <limit effort="1000.0" lower="-1.570796325" upper="1.570796325" velocity="0"/>
  </joint>

  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin rpy="0 3.141592653 1.570796325" xyz="0.14679 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- This is descibed in child frame -->
    <limit effort="1000.0" lower="-1.570796325" upper="1.570796325" velocity="0"/>
  </joint>

  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin rpy="3.141592653 0 1.570796325" xyz="0.17751 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000.0" lower="-1.570796325" upper="1.570796325" velocity="0"/>
  </joint>
</robot>

