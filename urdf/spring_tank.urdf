<?xml version="1.0"?>
<!--
  The paper's Fig. 6 (Ortiz & Barhorst): a rigid open tank on a cart that slides along the
  world x axis on a spring K and a damper C (give those in the scenario's
  [structure.joints.slider] table: stiffness = 20000 N/m, damping = 266.83 N s/m).

  Joint "slider" (prismatic, world x): q = cart displacement, m.
  Link "cart": the tank's walls (everything but the liquid), M = 356 kg. Drawn and weighed as
  an open steel box of 10 mm plates: inner 1.0 x 1.0 x 1.0 m (width x depth x height), outer
  1.02 x 1.02, bottom plate 10 mm; a uniform plate density of 7007 kg/m^3 gives 356 kg. The
  centre of mass and inertia below are those plates' (computed, about the COM).
  The cart frame's origin is the underside of the bottom plate, on the slider axis.
  Link "tank": massless, on a fixed joint; its frame is the tank frame T: origin at the centre
  of the inner bottom (10 mm above the cart origin), x along the width = the slider axis,
  y along the depth (out of the slosh plane), z up.
  The liquid is not in the URDF: sloshpin adds it from the <sloshpin:tank> element
  (width 1.0, depth 1.0, fill 0.5: the paper's b = E = 1 m, h = 0.5 m, m_l = 500 kg).
-->
<robot name="spring_tank" xmlns:sloshpin="https://sloshpin.dev/urdf">

  <material name="steel"><color rgba="0.55 0.58 0.62 0.35"/></material>
  <material name="ground"><color rgba="0.30 0.30 0.30 1.0"/></material>

  <!-- world-fixed base: a floor plate under the cart's travel -->
  <link name="base">
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="3.0 1.4 0.05"/></geometry>
      <material name="ground"/>
    </visual>
  </link>

  <joint name="slider" type="prismatic">
    <parent link="base"/>
    <child link="cart"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" effort="1e6" velocity="100.0"/>
  </joint>

  <link name="cart">
    <inertial>
      <origin xyz="0 0 0.406583" rpy="0 0 0"/>
      <mass value="356.0"/>
      <inertia ixx="92.8334" ixy="0" ixz="0" iyy="92.8334" iyz="0" izz="108.913"/>
    </inertial>
    <!-- bottom plate -->
    <visual>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><box size="1.02 1.02 0.01"/></geometry>
      <material name="steel"/>
    </visual>
    <!-- left wall (x = -b/2) and right wall (x = +b/2) -->
    <visual>
      <origin xyz="-0.505 0 0.51" rpy="0 0 0"/>
      <geometry><box size="0.01 1.02 1.0"/></geometry>
      <material name="steel"/>
    </visual>
    <visual>
      <origin xyz="0.505 0 0.51" rpy="0 0 0"/>
      <geometry><box size="0.01 1.02 1.0"/></geometry>
      <material name="steel"/>
    </visual>
    <!-- back wall (y = +E/2) and front wall (y = -E/2) -->
    <visual>
      <origin xyz="0 0.505 0.51" rpy="0 0 0"/>
      <geometry><box size="1.0 0.01 1.0"/></geometry>
      <material name="steel"/>
    </visual>
    <visual>
      <origin xyz="0 -0.505 0.51" rpy="0 0 0"/>
      <geometry><box size="1.0 0.01 1.0"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <joint name="tank_mount" type="fixed">
    <parent link="cart"/>
    <child link="tank"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
  </joint>

  <link name="tank"/>

  <sloshpin:tank link="tank" width="1.0" height="1.0" depth="1.0" fill="0.5"
                 density="1000" damping="0.05"/>

</robot>
