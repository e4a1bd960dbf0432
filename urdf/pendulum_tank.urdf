<?xml version="1.0"?>
<!--
  The paper's experimental pendulum (Ortiz & Barhorst, eqs. 47-49; PHYSICS.md section 5):
  a rigid pendulum carrying a small open container of water.

  Joint "pivot" (revolute about the world y axis), 1.0 m above the base frame's origin.
  q = the pendulum angle, rad; q = 0 hangs straight down.
  Sign convention (checked in tests/test_urdf_models.py): q > 0 is a right-handed rotation
  about +y, which turns +z towards +x and +x towards -z. The tank, hanging at -z, therefore
  swings towards -x (tank origin at (-l sin q, 0, -l cos q) from the pivot), and the tank's
  own x axis tips down (its +x wall, the right wall, goes down). The paper's q1(0) = -26 deg
  therefore starts with the tank displaced towards +x, its right wall raised.
  Passive elements go in the scenario: [structure.joints.pivot] damping = 0.01 N m s,
  pin_friction = { coefficient = 0.40, radius = 0.0125 }.

  Link "pendulum": everything but the liquid, M = 1.95 kg with its centre of mass d = 0.4 m
  below the pivot and inertia I = 0.4 kg m^2 about the pivot axis (y): about the COM,
  iyy = I - M d^2 = 0.4 - 1.95 * 0.16 = 0.088 kg m^2. The paper gives only I; the other two
  principal values are chosen as for a slender arm along z: ixx = iyy = 0.088 (the arm's
  bending axes alike) and izz = 0.003 kg m^2 (about the arm's axis: the container and arm
  cross-section, radius of gyration about 4 cm). They satisfy the triangle inequalities;
  they do not enter the planar motion.
  Link "tank": massless, fixed; its frame is the tank frame T: origin at the inside of the
  container bottom, l = 0.543 m below the pivot, z pointing up towards the pivot at q = 0,
  x along the swing direction (world x at q = 0), y = the joint axis. The slosh plane is the
  x-z plane, the plane of the swing.
  Tank element: b = E = 0.098 m, h = 0.049 m, rho = 1000, damping 0.15 (of mu_crit = 2 omega_1).
  The container's height is not given in the paper: height = 0.1 m is our choice. It leaves
  51 mm of freeboard, about twice the 24 mm by which a surface held level at 26 deg stands
  above the still level at the walls (0.049 tan 26 deg).
  Visuals: a stand, the arm and thin (2 mm) acrylic walls; they carry no mass of their own.
-->
<robot name="pendulum_tank" xmlns:sloshpin="https://sloshpin.dev/urdf">

  <material name="frame"><color rgba="0.25 0.25 0.28 1.0"/></material>
  <material name="arm"><color rgba="0.70 0.45 0.20 1.0"/></material>
  <material name="acrylic"><color rgba="0.80 0.85 0.90 0.30"/></material>

  <!-- world-fixed support: a floor plate, a post and the pivot bar -->
  <link name="base">
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.5 0.4 0.02"/></geometry>
      <material name="frame"/>
    </visual>
    <visual>
      <origin xyz="0 0.15 0.51" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 1.0"/></geometry>
      <material name="frame"/>
    </visual>
    <visual>
      <origin xyz="0 0.075 1.0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0125" length="0.15"/></geometry>
      <material name="frame"/>
    </visual>
  </link>

  <joint name="pivot" type="revolute">
    <parent link="base"/>
    <child link="pendulum"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000.0" velocity="100.0"/>
  </joint>

  <link name="pendulum">
    <inertial>
      <origin xyz="0 0 -0.4" rpy="0 0 0"/>
      <mass value="1.95"/>
      <inertia ixx="0.088" ixy="0" ixz="0" iyy="0.088" iyz="0" izz="0.003"/>
    </inertial>
    <!-- arm from the pivot to the top of the container -->
    <visual>
      <origin xyz="0 0 -0.2215" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.443"/></geometry>
      <material name="arm"/>
    </visual>
    <!-- container: bottom plate under the tank frame, walls 0.1 m high -->
    <visual>
      <origin xyz="0 0 -0.544" rpy="0 0 0"/>
      <geometry><box size="0.102 0.102 0.002"/></geometry>
      <material name="acrylic"/>
    </visual>
    <visual>
      <origin xyz="-0.05 0 -0.493" rpy="0 0 0"/>
      <geometry><box size="0.002 0.102 0.1"/></geometry>
      <material name="acrylic"/>
    </visual>
    <visual>
      <origin xyz="0.05 0 -0.493" rpy="0 0 0"/>
      <geometry><box size="0.002 0.102 0.1"/></geometry>
      <material name="acrylic"/>
    </visual>
    <visual>
      <origin xyz="0 0.05 -0.493" rpy="0 0 0"/>
      <geometry><box size="0.098 0.002 0.1"/></geometry>
      <material name="acrylic"/>
    </visual>
    <visual>
      <origin xyz="0 -0.05 -0.493" rpy="0 0 0"/>
      <geometry><box size="0.098 0.002 0.1"/></geometry>
      <material name="acrylic"/>
    </visual>
    <!-- cross bar holding the container's rim -->
    <visual>
      <origin xyz="0 0 -0.444" rpy="0 0 0"/>
      <geometry><box size="0.102 0.02 0.004"/></geometry>
      <material name="arm"/>
    </visual>
  </link>

  <joint name="tank_mount" type="fixed">
    <parent link="pendulum"/>
    <child link="tank"/>
    <origin xyz="0 0 -0.543" rpy="0 0 0"/>
  </joint>

  <link name="tank"/>

  <sloshpin:tank link="tank" width="0.098" height="0.1" depth="0.098" fill="0.049"
                 density="1000" damping="0.15"/>

</robot>
