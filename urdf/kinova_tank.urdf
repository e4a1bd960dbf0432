<?xml version="1.0" encoding="utf-8"?>
<!--
  Kinova Jaco2 (j2s6s200: 6 joints, 2-finger hand) carrying a tank of water (sloshpin's
  kinova-carry scenario, demos/kinova-carry.toml).
  Derived from example-robot-data 6.0.0 (robots/kinova_description/robots/kinova.urdf,
  from Kinovarobotics/kinova-ros, BSD; the robot's own description keeps its licence):
  kinematics, inertias and meshes unchanged, the meshes by package:// (sloshpin resolves
  them from the installed example-robot-data); <transmission> elements removed (it has no
  <gazebo> ones). The fingers are fixed joints in the original already.
  Joints j2s6s200_joint_1, _4 and _6 are "continuous" (Pinocchio: cos, sin in q); _2, _3
  and _5 revolute.
  Added: a tank of 0.2 x 0.15 x 0.1 m (width x height x depth), 60 % full of water
  (fill 0.09 m, 1.80 kg), on the end frame j2s6s200_end_effector, hanging below the hand.

  How the mount was chosen. The carry pose is
      q0 = (0, 160, 240, 0, 80, 0) deg   (joints 1 to 6)
  the upper arm 20 deg forward of vertical, the forearm about level, the hand pointing
  straight down: with joint_4 = 0 the axes of joints 2, 3 and 5 are all along the world's
  x, and the hand points down whenever joint_5 = joint_3 - joint_2 (mod 360 deg), here
  240 - 160 = 80. All three revolute angles are inside the URDF's limits. At q0,
  Pinocchio's forward kinematics (pin.buildModelFromUrdf on the original file,
  data.oMf of j2s6s200_end_effector) gives the end frame E at p = (0.0098, 0.4466, 0.4510)
  m with R = [[0, 1, 0], [0, 0, -1], [-1, 0, 0]] (to 2e-11): E's x axis points down. The
  wanted tank frame T is upright with x along the world's y (the reach direction, the
  plane in which joints 2, 3 and 5 move it), y along the world's -x, z up, and its origin
  0.175 m straight below E's. The mount is E^-1 T: xyz = (0.175, 0, 0) in E, rotation
  [[0, 0, -1], [0, -1, 0], [-1, 0, 0]], i.e. rpy = (0, pi/2, pi) (Pinocchio's
  matrixToRpy is degenerate at pitch pi/2 and returns an equivalent triple). Clearance:
  the lowest vertex of the finger meshes at q0 is 2.4 mm below E's origin (z = 0.4486 m),
  the tank's lid (0.15 m inner height + 3 mm wall above T's origin) 19.6 mm below that.
-->
<robot name="kinova_tank" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:sloshpin="https://sloshpin.dev/urdf">
    <material name="black">
        <color rgba="0.0 0.0 0.0 1.0"/>
    </material>
    <material name="blue">
        <color rgba="0.0 0.0 0.8 1.0"/>
    </material>
    <material name="green">
        <color rgba="0.0 0.8 0.0 1.0"/>
    </material>
    <material name="grey">
        <color rgba="0.2 0.2 0.2 1.0"/>
    </material>
    <material name="light_grey">
        <color rgba="0.4 0.4 0.4 1.0"/>
    </material>
    <material name="orange">
        <color rgba="1.0 0.423529411765 0.0392156862745 1.0"/>
    </material>
    <material name="brown">
        <color rgba="0.870588235294 0.811764705882 0.764705882353 1.0"/>
    </material>
    <material name="red">
        <color rgba="0.8 0.0 0.0 1.0"/>
    </material>
    <material name="white">
        <color rgba="1.0 1.0 1.0 1.0"/>
    </material>
    <!-- Xacro:Properties -->
    <!-- [m] -->
    <!-- Base link -->
    <link name="base">
      <inertial>
        <mass value="0.0"/>
        <origin rpy="0 0 0" xyz="0 0 0"/>
        <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
      </inertial>
    </link>

    <link name="j2s6s200_link_base">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/base.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.3 0.3 0.3 1"/>
            </material>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/base.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.46784"/>
            <origin rpy="0 0 0" xyz="0 0 0.1255"/>
            <inertia ixx="0.000951270861568" ixy="0" ixz="0" iyy="0.000951270861568" iyz="0" izz="0.000374272"/>
        </inertial>
    </link>
    <joint name="jaco_mounting_block_to_j2s6s200_link_base" type="fixed">
        <parent link="base"/>
        <child link="j2s6s200_link_base"/>
        <axis xyz="0 0 0"/>
        <limit effort="0" lower="0" upper="0" velocity="0"/>
        <origin rpy="0 0 1.57079632679" xyz="0.000 0.000 0.000"/>
        <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="j2s6s200_link_1">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/shoulder.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.3 0.3 0.3 1"/>
            </material>
        </visual>
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_big.dae"/>
            </geometry>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/shoulder.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.7477"/>
            <origin xyz="0 -0.002 -0.0605"/>
            <inertia ixx="0.00152031725204" ixy="0" ixz="0" iyy="0.00152031725204" iyz="0" izz="0.00059816"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_1" type="continuous">
        <parent link="j2s6s200_link_base"/>
        <child link="j2s6s200_link_1"/>
        <axis xyz="0 0 1"/>
        <limit effort="40" lower="-6.28318530718" upper="6.28318530718" velocity="0.628318530718"/>
        <origin rpy="0 3.14159265359 0" xyz="0 0 0.15675"/>
        <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="j2s6s200_link_2">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/arm.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.3 0.3 0.3 1"/>
            </material>
        </visual>
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_big.dae"/>
            </geometry>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/arm.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.99"/>
            <origin xyz="0 -0.2065 -0.01"/>
            <inertia ixx="0.010502207991" ixy="0" ixz="0" iyy="0.000792" iyz="0" izz="0.010502207991"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_2" type="revolute">
        <parent link="j2s6s200_link_1"/>
        <child link="j2s6s200_link_2"/>
        <axis xyz="0 0 1"/>
        <limit effort="80" lower="0.820304748437" upper="5.46288055874" velocity="0.628318530718"/>
        <origin rpy="-1.57079632679 0 3.14159265359" xyz="0 0.0016 -0.11875"/>
        <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="j2s6s200_link_3">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/forearm.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.3 0.3 0.3 1"/>
            </material>
        </visual>
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_big.dae"/>
            </geometry>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/forearm.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.6763"/>
            <origin xyz="0 0.081 -0.0086"/>
            <inertia ixx="0.00142022431908" ixy="0" ixz="0" iyy="0.000304335" iyz="0" izz="0.00142022431908"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_3" type="revolute">
        <parent link="j2s6s200_link_2"/>
        <child link="j2s6s200_link_3"/>
        <axis xyz="0 0 1"/>
        <limit effort="40" lower="0.331612557879" upper="5.9515727493" velocity="0.628318530718"/>
        <origin rpy="0 3.14159265359 0" xyz="0 -0.410 0"/>
        <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="j2s6s200_link_4">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_1.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.3 0.3 0.3 1"/>
            </material>
        </visual>
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_small.dae"/>
            </geometry>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_1.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.463"/>
            <origin xyz="0 0.0028848942 -0.0541932613"/>
            <inertia ixx="0.0004321316048" ixy="0" ixz="0" iyy="0.0004321316048" iyz="0" izz="9.26e-05"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_4" type="continuous">
        <parent link="j2s6s200_link_3"/>
        <child link="j2s6s200_link_4"/>
        <axis xyz="0 0 1"/>
        <limit effort="20" lower="-6.28318530718" upper="6.28318530718" velocity="0.837758040957"/>
        <origin rpy="-1.57079632679 0 3.14159265359" xyz="0 0.2073 -0.0114"/>
        <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="j2s6s200_link_5">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_2.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.3 0.3 0.3 1"/>
            </material>
        </visual>
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_small.dae"/>
            </geometry>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_2.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.463"/>
            <origin xyz="0 0.0497208855 -0.0028562765"/>
            <inertia ixx="0.0004321316048" ixy="0" ixz="0" iyy="9.26e-05" iyz="0" izz="0.0004321316048"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_5" type="revolute">
        <parent link="j2s6s200_link_4"/>
        <child link="j2s6s200_link_5"/>
        <axis xyz="0 0 1"/>
        <limit effort="20" lower="0.523598775598" upper="5.75958653158" velocity="0.837758040957"/>
        <origin rpy="1.57079632679 0 3.14159265359" xyz="0 0 -0.10375"/>
        <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="j2s6s200_link_6">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/hand_2finger.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.3 0.3 0.3 1"/>
            </material>
        </visual>
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_small.dae"/>
            </geometry>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/hand_2finger.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.99"/>
            <origin xyz="0 0 -0.06"/>
            <inertia ixx="0.0003453236187" ixy="0" ixz="0" iyy="0.0003453236187" iyz="0" izz="0.0005816"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_6" type="continuous">
        <parent link="j2s6s200_link_5"/>
        <child link="j2s6s200_link_6"/>
        <axis xyz="0 0 1"/>
        <limit effort="20" lower="-6.28318530718" upper="6.28318530718" velocity="0.837758040957"/>
        <origin rpy="-1.57079632679 0 3.14159265359" xyz="0 0.10375 0"/>
        <dynamics damping="0.0" friction="0.0"/>
    </joint>
    <link name="j2s6s200_end_effector">
      <inertial>
        <mass value="0.0"/>
        <origin rpy="0 0 0" xyz="0 0 0"/>
        <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
      </inertial>
    </link>
    <joint name="j2s6s200_joint_end_effector" type="fixed">
        <parent link="j2s6s200_link_6"/>
        <child link="j2s6s200_end_effector"/>
        <axis xyz="0 0 0"/>
        <limit effort="2000" lower="0" upper="0" velocity="1"/>
        <!-- <origin rpy="3.14159265359 0 1.57079632679" xyz="0 0 -0.1600"/> -->
        <origin rpy="3.14159265359 1.57079632679 0" xyz="0 0 -0.1600"/>
    </joint>
    <link name="j2s6s200_link_finger_1">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_proximal.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.792156862745098 0.819607843137255 0.933333333333333 1"/>
            </material>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_proximal.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.01"/>
            <origin xyz="0.022 0 0"/>
            <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_finger_1" type="fixed">
        <parent link="j2s6s200_link_6"/>
        <child link="j2s6s200_link_finger_1"/>
        <axis xyz="0 0 1"/>
        <origin rpy="-1.570796327 .649262481663582 1.57079632679490" xyz="-0.0025 0.03095 -0.11482"/>
        <limit effort="2" lower="0" upper="1.51" velocity="1"/>
    </joint>
    <link name="j2s6s200_link_finger_tip_1">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_distal.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.792156862745098 0.819607843137255 0.933333333333333 1"/>
            </material>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_distal.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.01"/>
            <origin xyz="0.022 0 0"/>
            <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_finger_tip_1" type="fixed">
        <parent link="j2s6s200_link_finger_1"/>
        <child link="j2s6s200_link_finger_tip_1"/>
        <axis xyz="0 0 1"/>
        <origin rpy="0 0 0" xyz="0.044 -0.003 0"/>
        <limit effort="2" lower="0" upper="2" velocity="1"/>
    </joint>
    <link name="j2s6s200_link_finger_2">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_proximal.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.792156862745098 0.819607843137255 0.933333333333333 1"/>
            </material>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_proximal.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.01"/>
            <origin xyz="0.022 0 0"/>
            <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_finger_2" type="fixed">
        <parent link="j2s6s200_link_6"/>
        <child link="j2s6s200_link_finger_2"/>
        <axis xyz="0 0 1"/>
        <origin rpy="-1.570796327 .649262481663582 -1.57079632679490" xyz="-0.0025 -0.03095 -0.11482"/>
        <limit effort="2" lower="0" upper="1.51" velocity="1"/>
    </joint>
    <link name="j2s6s200_link_finger_tip_2">
        <visual>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_distal.dae"/>
            </geometry>
            <material name="carbon_fiber">
                <color rgba="0.792156862745098 0.819607843137255 0.933333333333333 1"/>
            </material>
        </visual>
        <collision>
            <geometry>
                <mesh filename="package://example-robot-data/robots/kinova_description/meshes/finger_distal.dae"/>
            </geometry>
        </collision>
        <inertial>
            <mass value="0.01"/>
            <origin xyz="0.022 0 0"/>
            <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
        </inertial>
    </link>
    <joint name="j2s6s200_joint_finger_tip_2" type="fixed">
        <parent link="j2s6s200_link_finger_2"/>
        <child link="j2s6s200_link_finger_tip_2"/>
        <axis xyz="0 0 1"/>
        <origin rpy="0 0 0" xyz="0.044 -0.003 0"/>
        <limit effort="2" lower="0" upper="2" velocity="1"/>
    </joint>

  <!-- sloshpin: the tank. Link "tank" is the tank frame T (origin at the centre of the inner
       bottom, x along the width, y along the depth, z up) and carries the walls only: 3 mm
       acrylic (1190 kg/m^3), 0.4641 kg with the lid; inertia about its centre of mass
       (thin plates; the same tank as urdf/ur5_tank.urdf). sloshpin adds the liquid from the
       sloshpin:tank element and draws the walls and the liquid itself, so the link has no
       visual. The mount: see the comment at the top. -->
  <joint name="tank_mount" type="fixed">
    <parent link="j2s6s200_end_effector"/>
    <child link="tank"/>
    <origin xyz="0.175 0 0" rpy="0 1.570796327 3.141592654"/>
  </joint>
  <link name="tank">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="0.4641"/>
      <inertia ixx="0.00221477" ixy="0" ixz="0" iyy="0.0037317" iyz="0" izz="0.00306997"/>
    </inertial>
  </link>
  <sloshpin:tank link="tank" width="0.2" height="0.15" depth="0.1" fill="0.09" density="1000" damping="0.05"/>
</robot>
