<?xml version="1.0"?>
<!--
  The two-link planar arm of Huang, Ge & Lee, "An adaptive impedance control
  scheme for constrained robots", Section 5 (see docs/paper-reading.md).

  Paper parameters (per link i = 1, 2):
    l_i = 0.3 m      link length (joint axis to joint axis / tip)
    m_i = 0.1 kg     link mass, centre of mass at mid-link (0.15 m)
    I_i = 0.3 kg m^2 moment of inertia about the centre of mass, axis normal
                     to the plane of motion (izz below)
  The arm moves in the world x-y plane: both joints rotate about z. The base
  sits at the world origin. Gravity (9.81 m/s^2 along -y) is set by the model
  loader, not here (URDF has no gravity element).

  ixx and iyy are not given by the paper and do not enter the planar dynamics
  (rotation is about z only). They are chosen so the tensor is physically
  valid (positive definite, ixx + iyy >= izz, ixx + izz >= iyy, iyy + izz >= ixx),
  which other physics engines require.

  Joints are `revolute` with wide limits (not `continuous`) so that Pinocchio
  gives nq = nv = 2.
-->
<robot name="planar_2link">
  <material name="base_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="link1_blue"><color rgba="0.12 0.47 0.71 1"/></material>
  <material name="link2_orange"><color rgba="1.0 0.50 0.05 1"/></material>
  <material name="joint_dark"><color rgba="0.15 0.15 0.15 1"/></material>

  <link name="base">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.02"/></geometry>
      <material name="base_grey"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-100" upper="100" effort="1000" velocity="1000"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.16" ixy="0" ixz="0" iyy="0.16" iyz="0" izz="0.3"/>
    </inertial>
    <visual>
      <!-- a cylinder's axis is its local z: pitch it by pi/2 to lie along x -->
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.012" length="0.3"/></geometry>
      <material name="link1_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.03"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-100" upper="100" effort="1000" velocity="1000"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.16" ixy="0" ixz="0" iyy="0.16" iyz="0" izz="0.3"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.012" length="0.3"/></geometry>
      <material name="link2_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.03"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>

  <!-- The task-space point r = (x, y) of the paper: the tip of link 2. -->
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tip">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.014"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
</robot>
