<?xml version="1.0"?>
<!-- Two-wheeled balancing robot.
     Frame: x runs along the wheel axle, y is the driving direction, z is up; the
     base frame sits on the ground between the wheels. Balancing means keeping the
     roll (rotation about x) near zero. -->
<robot name="balancebot">
  <material name="body_blue"><color rgba="0.2 0.35 0.8 1"/></material>
  <material name="tyre_black"><color rgba="0.1 0.1 0.1 1"/></material>

  <!-- torso: 0.2 m wide (x), 0.05 m deep (y), 0.4 m tall (z), 0.8 kg, centred 0.3 m up -->
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.3"/>
      <mass value="0.8"/>
      <!-- solid box: I = m (a^2 + b^2) / 12 -->
      <inertia ixx="0.0108333" iyy="0.0133333" izz="0.0028333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.3"/>
      <geometry><box size="0.2 0.05 0.4"/></geometry>
      <material name="body_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.3"/>
      <geometry><box size="0.2 0.05 0.4"/></geometry>
    </collision>
  </link>

  <!-- wheels: radius 0.1 m, 0.02 m wide, 0.1 kg; the cylinder axis is turned onto x -->
  <link name="left_wheel">
    <contact><lateral_friction value="0.8"/></contact>
    <inertial>
      <mass value="0.1"/>
      <!-- solid cylinder: I_axis = m r^2 / 2, I_across = m (3 r^2 + h^2) / 12 -->
      <inertia ixx="0.0005" iyy="0.0002533" izz="0.0002533" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.1" length="0.02"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.1" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="torso_to_left_wheel" type="continuous">
    <parent link="torso"/>
    <child link="left_wheel"/>
    <origin xyz="-0.12 0 0.1"/>
    <axis xyz="1 0 0"/>
  </joint>

  <link name="right_wheel">
    <contact><lateral_friction value="0.8"/></contact>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.0005" iyy="0.0002533" izz="0.0002533" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.1" length="0.02"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.1" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="torso_to_right_wheel" type="continuous">
    <parent link="torso"/>
    <child link="right_wheel"/>
    <origin xyz="0.12 0 0.1"/>
    <axis xyz="1 0 0"/>
  </joint>
</robot>
