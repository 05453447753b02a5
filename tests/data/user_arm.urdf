<?xml version="1.0"?>
<!-- A three-joint arm written by hand (not from a robot vendor): a yaw base, a shoulder and an
     elbow pitching in a vertical plane, aluminium-tube links with a motor at each joint.
     Masses [kg], lengths [m], effort limits [N·m] and speeds [rad/s] of a small cobot. -->
<robot name="user_arm">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="3.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="turret">
    <inertial>
      <origin xyz="0 0 0.08"/>
      <mass value="2.5"/>
      <inertia ixx="0.008" iyy="0.008" izz="0.006" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.004" iyy="0.045" izz="0.045" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0.17 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.002" iyy="0.018" izz="0.018" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="base_yaw" type="revolute">
    <parent link="base"/><child link="turret"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.5" effort="60"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="turret"/><child link="upper_arm"/>
    <origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="2.5" effort="80"/>
  </joint>
  <joint name="elbow_pitch" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="2.4" velocity="3.0" effort="30"/>
  </joint>
  <joint name="tool_fixed" type="fixed">
    <parent link="forearm"/><child link="tool"/>
    <origin xyz="0.34 0 0"/>
  </joint>
</robot>
