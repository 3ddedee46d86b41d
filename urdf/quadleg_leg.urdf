<?xml version="1.0"?>
<!-- Generated from quadleg's Leg (leg/src/leg.rs) by gen/src/urdf.rs: do not edit;
     `cargo xtask generate` rewrites it. Frames: docs/model.md §1; see docs/visualize.md. -->
<robot name="quadleg_leg">
  <material name="hip">
    <color rgba="0.839 0.153 0.157 1"/>
  </material>
  <material name="thigh">
    <color rgba="0.122 0.467 0.706 1"/>
  </material>
  <material name="shank">
    <color rgba="0.173 0.627 0.173 1"/>
  </material>
  <material name="foot">
    <color rgba="0.2 0.2 0.2 1"/>
  </material>
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0 0.06 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00012" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.00012"/>
    </inertial>
    <visual>
      <origin xyz="0 0.06 0" rpy="-1.5707963267948966 0 0"/>
      <geometry>
        <cylinder radius="0.02" length="0.12"/>
      </geometry>
      <material name="hip"/>
    </visual>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.18 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.00324" iyz="0" izz="0.00324"/>
    </inertial>
    <visual>
      <origin xyz="0.18 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.015" length="0.36"/>
      </geometry>
      <material name="thigh"/>
    </visual>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.175 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.00162" iyz="0" izz="0.00162"/>
    </inertial>
    <visual>
      <origin xyz="0.18 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.012" length="0.36"/>
      </geometry>
      <material name="shank"/>
    </visual>
  </link>
  <link name="foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.018"/>
      </geometry>
      <material name="foot"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="20" velocity="20"/>
  </joint>
  <joint name="joint2" type="revolute">
    <origin xyz="0 0.12 0" rpy="1.5707963267948966 0 0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="20" velocity="20"/>
  </joint>
  <joint name="joint3" type="revolute">
    <origin xyz="0.36 0 0" rpy="0 0 0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="20" velocity="20"/>
  </joint>
  <joint name="foot_joint" type="fixed">
    <origin xyz="0.36 0 0" rpy="0 0 0"/>
    <parent link="link3"/>
    <child link="foot"/>
  </joint>
</robot>
