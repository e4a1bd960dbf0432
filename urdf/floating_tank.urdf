<?xml version="1.0"?>
<!--
  A floating body carrying a tank of water: a small hull (a boat on the water, or a platform
  hovering under its lift) with no joint to the world. Load it with a floating base:
  sloshpin.load("urdf/floating_tank.urdf", root="free-flyer"), or [structure] root =
  "free-flyer" in a scenario; q = (x, y, z, qx, qy, qz, qw) of the hull frame in the world,
  v = (vx, vy, vz, wx, wy, wz) in the hull frame (Pinocchio's free-flyer).

  Link "hull" (the free-flyer body): a uniform box 0.5 x 0.3 x 0.2 m (length along x, beam
  along y, height), 4.0 kg, its frame at the centre of the deck (the box's top face), x
  forward, z up. Centre of mass 0.1 m below the deck; inertia about it, m (b^2 + c^2) / 12:
  ixx = 4 (0.3^2 + 0.2^2) / 12 = 0.043333, iyy = 4 (0.5^2 + 0.2^2) / 12 = 0.096667,
  izz = 4 (0.5^2 + 0.3^2) / 12 = 0.113333 kg m^2. The hull's centre of mass, and that of
  the whole (hull + walls + liquid, z = -0.044 m), lies below the deck: a vertical force on
  the hull frame holds the body like a pendulum, upright.
  Link "tank" (fixed on the deck): the tank frame T, origin at the centre of the tank's inner
  bottom, 3 mm (the bottom wall) above the deck, axes along the hull's: the liquid sloshes
  along the hull's length. It carries the walls only: 3 mm acrylic (1190 kg/m^3), 0.4641 kg
  with the lid, inertia about its centre of mass (the same tank as urdf/ur5_tank.urdf).
  The liquid is not in the URDF: sloshpin adds it from the <sloshpin:tank> element (0.2 x
  0.15 x 0.1 m, width x height x depth, 60 % full: fill 0.09 m, 1.80 kg of water).
-->
<robot name="floating_tank" xmlns:sloshpin="https://sloshpin.dev/urdf">

  <material name="hull"><color rgba="0.85 0.55 0.25 1.0"/></material>

  <link name="hull">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.043333" ixy="0" ixz="0" iyy="0.096667" iyz="0" izz="0.113333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.5 0.3 0.2"/></geometry>
      <material name="hull"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.5 0.3 0.2"/></geometry>
    </collision>
  </link>

  <joint name="tank_mount" type="fixed">
    <parent link="hull"/>
    <child link="tank"/>
    <origin xyz="0 0 0.003" rpy="0 0 0"/>
  </joint>
  <link name="tank">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="0.4641"/>
      <inertia ixx="0.00221477" ixy="0" ixz="0" iyy="0.0037317" iyz="0" izz="0.00306997"/>
    </inertial>
  </link>

  <sloshpin:tank link="tank" width="0.2" height="0.15" depth="0.1" fill="0.09"
                 density="1000" damping="0.05"/>
</robot>
