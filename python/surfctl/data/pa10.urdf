<?xml version="1.0"?>
<!--
  Mitsubishi PA10-7C, 7-DOF arm, for surfctl.  See docs/pa10.md for every choice.

  Geometry: the 0.315 / 0.450 / 0.500 / 0.080 m variant ("variant A": base to S2,
  S2 to E1, E1 to W1, W1 to mechanical flange).  base_link origin on the bottom mounting
  surface, z up.  Every link frame sits on its joint and is parallel to base_link
  at q = 0, where the arm points straight up and the flange (link7 frame) is at
  (0, 0, 1.345).  Roll joints j1 j3 j5 j7 turn about +z, pitch joints j2 j4 j6
  about +y.  tool_link is the flange; the tool tip offset is set by the software.

  Source tags (repository, path and commit in third_party_notes.md):
    [OHRP]   OpenHRP3 / Choreonoid PA10 sample model (data credited to MHI)
    [NUS]    "manufacturer" physical parameters (NUS page, quoted in MBDyn / siconos)
    [FGM07]  standard DH table (Fumagalli, Gaias, Masarati 2007, in MBDyn)
    [AUR-G]  AUROVA aurobot pa10-green URDF (inertia tensors)
    [ORV]    OpenRAVE PA10 model
    [HUM]    INRIA HuMAnS PA10 model (torque limits)
    paper    the seed paper (joint position and velocity limits)
    estimate our own estimate, no source
  Units: m, rad, kg, kg m^2, N m, rad/s.
  Inertia: about the COM, in link-frame-aligned axes.  Products of inertia are 0:
  the only source values ([AUR-G]) are placeholder-sized (5e-6) or small and of
  unclear frame.  No reflected motor inertia, friction or damping here (docs/pa10.md).
  Collision = visual geometry: [OHRP] Choreonoid PA10.body primitives, mapped to
  this +y-pitch convention by (x, y, z) -> (-y, x, z); a Choreonoid "axis x"
  cylinder becomes an axis-y cylinder (rpy = pi/2 0 0).  URDF has no capsule: a
  capsule of radius r and height h (h = length of its cylindrical section) is a
  cylinder r, h plus two spheres r centred on the cylinder's end faces.
-->
<robot name="pa10_7c">
  <material name="pa10_white"><color rgba="0.92 0.92 0.90 1"/></material>
  <material name="pa10_grey"><color rgba="0.45 0.47 0.50 1"/></material>
  <material name="pa10_dark"><color rgba="0.20 0.20 0.22 1"/></material>

  <link name="base_link">
    <!-- mass 3.04, COM (0 0 0.075) [OHRP].  Inertia: estimate, solid cylinder
         r 0.115 h 0.20 (the [OHRP] base shape); irrelevant for a fixed base. -->
    <inertial>
      <origin xyz="0 0 0.075"/>
      <mass value="3.04"/>
      <inertia ixx="0.020184" ixy="0" ixz="0" iyy="0.020184" iyz="0" izz="0.020102"/>
    </inertial>
    <!-- [OHRP] base cylinder r 0.115 h 0.20, z 0 to 0.20 -->
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.115" length="0.2"/></geometry><material name="pa10_grey"/></visual>
    <collision name="base_body"><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.115" length="0.2"/></geometry></collision>
  </link>

  <joint name="j1" type="revolute">  <!-- S1, shoulder roll -->
    <parent link="base_link"/>
    <child link="link1"/>
    <!-- [OHRP] j1 height; base to S2 = 0.315 [OHRP] [NUS] [FGM07] [AUR-G] [ORV] -->
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- position, velocity: paper; effort: [HUM] -->
    <limit lower="-3.1" upper="3.1" velocity="0.6" effort="158"/>
  </joint>

  <link name="link1">
    <!-- mass 9.78, COM [OHRP] (absolute height 0.14818 minus 0.200); inertia [AUR-G] -->
    <inertial>
      <origin xyz="0 0 -0.0518"/>
      <mass value="9.78"/>
      <inertia ixx="0.110697" ixy="0" ixz="0" iyy="0.084268" iyz="0" izz="0.054080"/>
    </inertial>
    <!-- [OHRP] turntable plate; shoulder yoke capsules r 0.058 h 0.062 at Choreonoid
         (0.085 0 0.09) and (-0.09 0 0.09) -->
    <visual><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.115" length="0.02"/></geometry><material name="pa10_white"/></visual>
    <collision name="link1_plate"><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.115" length="0.02"/></geometry></collision>
    <visual><origin xyz="0 0.085 0.09"/><geometry><cylinder radius="0.058" length="0.062"/></geometry><material name="pa10_white"/></visual>
    <collision name="link1_yoke_pos_cyl"><origin xyz="0 0.085 0.09"/><geometry><cylinder radius="0.058" length="0.062"/></geometry></collision>
    <visual><origin xyz="0 0.085 0.059"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link1_yoke_pos_end0"><origin xyz="0 0.085 0.059"/><geometry><sphere radius="0.058"/></geometry></collision>
    <visual><origin xyz="0 0.085 0.121"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link1_yoke_pos_end1"><origin xyz="0 0.085 0.121"/><geometry><sphere radius="0.058"/></geometry></collision>
    <visual><origin xyz="0 -0.09 0.09"/><geometry><cylinder radius="0.058" length="0.062"/></geometry><material name="pa10_white"/></visual>
    <collision name="link1_yoke_neg_cyl"><origin xyz="0 -0.09 0.09"/><geometry><cylinder radius="0.058" length="0.062"/></geometry></collision>
    <visual><origin xyz="0 -0.09 0.059"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link1_yoke_neg_end0"><origin xyz="0 -0.09 0.059"/><geometry><sphere radius="0.058"/></geometry></collision>
    <visual><origin xyz="0 -0.09 0.121"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link1_yoke_neg_end1"><origin xyz="0 -0.09 0.121"/><geometry><sphere radius="0.058"/></geometry></collision>
  </link>

  <joint name="j2" type="revolute">  <!-- S2, shoulder pitch -->
    <parent link="link1"/>
    <child link="link2"/>
    <!-- [OHRP] split of 0.315; +y pitch axis as [NUS] [FGM07] [AUR-G] -->
    <origin xyz="0 0 0.115" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- position, velocity: paper; effort: [HUM] -->
    <limit lower="-1.6" upper="1.6" velocity="0.6" effort="158"/>
  </joint>

  <link name="link2">
    <!-- mass 8.41, COM 0.06325 above S2 [NUS]; inertia [AUR-G], MDH y and z swapped -->
    <inertial>
      <origin xyz="0 0 0.06325"/>
      <mass value="8.41"/>
      <inertia ixx="0.177079" ixy="0" ixz="0" iyy="0.173903" iyz="0" izz="0.018440"/>
    </inertial>
    <!-- [OHRP] shoulder housing (pitch axis, Choreonoid (-0.002 0 0)); upper arm -->
    <visual><origin xyz="0 -0.002 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.15"/></geometry><material name="pa10_grey"/></visual>
    <collision name="link2_shoulder"><origin xyz="0 -0.002 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.15"/></geometry></collision>
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.06" length="0.26"/></geometry><material name="pa10_white"/></visual>
    <collision name="link2_upper_arm"><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.06" length="0.26"/></geometry></collision>
  </link>

  <joint name="j3" type="revolute">  <!-- S3, upper-arm roll -->
    <parent link="link2"/>
    <child link="link3"/>
    <!-- [OHRP] split; S2 to E1 = 0.450 [OHRP] [NUS] [FGM07] [AUR-G] [ORV] -->
    <origin xyz="0 0 0.28" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- position, velocity: paper; effort: [HUM] -->
    <limit lower="-3.0" upper="3.0" velocity="1.2" effort="68"/>
  </joint>

  <link name="link3">
    <!-- mass 3.51 [NUS] ([OHRP] 3.52); COM 0.08944 below E1 [NUS] (0.17 - 0.08944); inertia [AUR-G] -->
    <inertial>
      <origin xyz="0 0 0.08056"/>
      <mass value="3.51"/>
      <inertia ixx="0.032979" ixy="0" ixz="0" iyy="0.017031" iyz="0" izz="0.022417"/>
    </inertial>
    <!-- [OHRP] roll housing; elbow fork capsules r 0.058 h 0.09 at Choreonoid (+-0.055 0 0.12) -->
    <visual><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.06" length="0.07"/></geometry><material name="pa10_white"/></visual>
    <collision name="link3_roll"><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.06" length="0.07"/></geometry></collision>
    <visual><origin xyz="0 0.055 0.12"/><geometry><cylinder radius="0.058" length="0.09"/></geometry><material name="pa10_white"/></visual>
    <collision name="link3_fork_pos_cyl"><origin xyz="0 0.055 0.12"/><geometry><cylinder radius="0.058" length="0.09"/></geometry></collision>
    <visual><origin xyz="0 0.055 0.075"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link3_fork_pos_end0"><origin xyz="0 0.055 0.075"/><geometry><sphere radius="0.058"/></geometry></collision>
    <visual><origin xyz="0 0.055 0.165"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link3_fork_pos_end1"><origin xyz="0 0.055 0.165"/><geometry><sphere radius="0.058"/></geometry></collision>
    <visual><origin xyz="0 -0.055 0.12"/><geometry><cylinder radius="0.058" length="0.09"/></geometry><material name="pa10_white"/></visual>
    <collision name="link3_fork_neg_cyl"><origin xyz="0 -0.055 0.12"/><geometry><cylinder radius="0.058" length="0.09"/></geometry></collision>
    <visual><origin xyz="0 -0.055 0.075"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link3_fork_neg_end0"><origin xyz="0 -0.055 0.075"/><geometry><sphere radius="0.058"/></geometry></collision>
    <visual><origin xyz="0 -0.055 0.165"/><geometry><sphere radius="0.058"/></geometry><material name="pa10_white"/></visual>
    <collision name="link3_fork_neg_end1"><origin xyz="0 -0.055 0.165"/><geometry><sphere radius="0.058"/></geometry></collision>
  </link>

  <joint name="j4" type="revolute">  <!-- E1, elbow pitch -->
    <parent link="link3"/>
    <child link="link4"/>
    <!-- [OHRP] split; elbow at 0.765 [OHRP] [NUS] [FGM07] -->
    <origin xyz="0 0 0.17" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- position, velocity: paper; effort: [HUM] -->
    <limit lower="-2.4" upper="2.4" velocity="1.2" effort="68"/>
  </joint>

  <link name="link4">
    <!-- mass 4.31, COM 0.04609 above E1 [NUS]; inertia [AUR-G], MDH y and z swapped -->
    <inertial>
      <origin xyz="0 0 0.04609"/>
      <mass value="4.31"/>
      <inertia ixx="0.051762" ixy="0" ixz="0" iyy="0.051407" iyz="0" izz="0.006329"/>
    </inertial>
    <!-- [OHRP] elbow housing (pitch axis) and forearm stack (r h z) -->
    <visual><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="pa10_grey"/></visual>
    <collision name="link4_elbow"><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision>
    <visual><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.046" length="0.02"/></geometry><material name="pa10_white"/></visual>
    <collision name="link4_forearm_0"><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.046" length="0.02"/></geometry></collision>
    <visual><origin xyz="0 0 0.08"/><geometry><cylinder radius="0.04" length="0.02"/></geometry><material name="pa10_white"/></visual>
    <collision name="link4_forearm_1"><origin xyz="0 0 0.08"/><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision>
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.032" length="0.02"/></geometry><material name="pa10_white"/></visual>
    <collision name="link4_forearm_2"><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.032" length="0.02"/></geometry></collision>
    <visual><origin xyz="0 0 0.13"/><geometry><cylinder radius="0.036" length="0.04"/></geometry><material name="pa10_white"/></visual>
    <collision name="link4_forearm_3"><origin xyz="0 0 0.13"/><geometry><cylinder radius="0.036" length="0.04"/></geometry></collision>
    <visual><origin xyz="0 0 0.17"/><geometry><cylinder radius="0.044" length="0.04"/></geometry><material name="pa10_white"/></visual>
    <collision name="link4_forearm_4"><origin xyz="0 0 0.17"/><geometry><cylinder radius="0.044" length="0.04"/></geometry></collision>
    <visual><origin xyz="0 0 0.22"/><geometry><cylinder radius="0.05" length="0.06"/></geometry><material name="pa10_white"/></visual>
    <collision name="link4_forearm_5"><origin xyz="0 0 0.22"/><geometry><cylinder radius="0.05" length="0.06"/></geometry></collision>
  </link>

  <joint name="j5" type="revolute">  <!-- E2, forearm roll -->
    <parent link="link4"/>
    <child link="link5"/>
    <!-- [OHRP] split; E1 to W1 = 0.500 [OHRP] [NUS] [FGM07] [AUR-G] [ORV] -->
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- position, velocity: paper; effort: [HUM] -->
    <limit lower="-4.5" upper="4.5" velocity="1.2" effort="17"/>
  </joint>

  <link name="link5">
    <!-- mass 3.45 [NUS] ([ORV] 4.01); COM 0.1647 below W1 [NUS] (0.25 - 0.1647); inertia [AUR-G] -->
    <inertial>
      <origin xyz="0 0 0.0853"/>
      <mass value="3.45"/>
      <inertia ixx="0.076687" ixy="0" ixz="0" iyy="0.077392" iyz="0" izz="0.006233"/>
    </inertial>
    <!-- [OHRP] roll housing; wrist fork boxes 0.03 x 0.07 x 0.27 at Choreonoid
         (+-0.065 0 0.14), x and y sizes swapped by the mapping -->
    <visual><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.06" length="0.07"/></geometry><material name="pa10_white"/></visual>
    <collision name="link5_roll"><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.06" length="0.07"/></geometry></collision>
    <visual><origin xyz="0 0.065 0.14"/><geometry><box size="0.07 0.03 0.27"/></geometry><material name="pa10_white"/></visual>
    <collision name="link5_fork_pos"><origin xyz="0 0.065 0.14"/><geometry><box size="0.07 0.03 0.27"/></geometry></collision>
    <visual><origin xyz="0 -0.065 0.14"/><geometry><box size="0.07 0.03 0.27"/></geometry><material name="pa10_white"/></visual>
    <collision name="link5_fork_neg"><origin xyz="0 -0.065 0.14"/><geometry><box size="0.07 0.03 0.27"/></geometry></collision>
  </link>

  <joint name="j6" type="revolute">  <!-- W1, wrist pitch -->
    <parent link="link5"/>
    <child link="link6"/>
    <!-- [OHRP] split; wrist at 1.265.  [OHRP]'s 2.5 mm lateral offset is left out (no other source has it) -->
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- position, velocity: paper; effort: [HUM]; velocity = 1.2 pi -->
    <limit lower="-2.9" upper="2.9" velocity="3.769911184307752" effort="17"/>
  </joint>

  <link name="link6">
    <!-- mass 1.46, COM 0.030 below W1 [NUS]; inertia [AUR-G], MDH y and z swapped -->
    <inertial>
      <origin xyz="0 0 -0.03"/>
      <mass value="1.46"/>
      <inertia ixx="0.012500" ixy="0" ixz="0" iyy="0.012500" iyz="0" izz="0.011431"/>
    </inertial>
    <!-- [OHRP] below-wrist stack (r h z), wrist housing (pitch axis), flange-side stack.
         The last disc reaches z 0.085, 5 mm past the 0.080 flange plane, as in [OHRP]. -->
    <visual><origin xyz="0 0 -0.12"/><geometry><cylinder radius="0.035" length="0.05"/></geometry><material name="pa10_white"/></visual>
    <collision name="link6_lower_0"><origin xyz="0 0 -0.12"/><geometry><cylinder radius="0.035" length="0.05"/></geometry></collision>
    <visual><origin xyz="0 0 -0.085"/><geometry><cylinder radius="0.03" length="0.02"/></geometry><material name="pa10_white"/></visual>
    <collision name="link6_lower_1"><origin xyz="0 0 -0.085"/><geometry><cylinder radius="0.03" length="0.02"/></geometry></collision>
    <visual><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.025" length="0.05"/></geometry><material name="pa10_white"/></visual>
    <collision name="link6_lower_2"><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.025" length="0.05"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.035" length="0.09"/></geometry><material name="pa10_grey"/></visual>
    <collision name="link6_wrist"><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.035" length="0.09"/></geometry></collision>
    <visual><origin xyz="0 0 0.044"/><geometry><cylinder radius="0.028" length="0.018"/></geometry><material name="pa10_white"/></visual>
    <collision name="link6_upper_0"><origin xyz="0 0 0.044"/><geometry><cylinder radius="0.028" length="0.018"/></geometry></collision>
    <visual><origin xyz="0 0 0.061"/><geometry><cylinder radius="0.033" length="0.018"/></geometry><material name="pa10_white"/></visual>
    <collision name="link6_upper_1"><origin xyz="0 0 0.061"/><geometry><cylinder radius="0.033" length="0.018"/></geometry></collision>
    <visual><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.036" length="0.02"/></geometry><material name="pa10_white"/></visual>
    <collision name="link6_upper_2"><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.036" length="0.02"/></geometry></collision>
  </link>

  <joint name="j7" type="revolute">  <!-- W2, flange roll -->
    <parent link="link6"/>
    <child link="link7"/>
    <!-- W1 to flange 0.080 [OHRP] [NUS] [FGM07] [AUR-G]; link7 frame on the mechanical flange -->
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- position, velocity: paper; effort: [HUM]; velocity = 1.2 pi -->
    <limit lower="-4.5" upper="4.5" velocity="3.769911184307752" effort="17"/>
  </joint>

  <link name="link7">
    <!-- mass 0.24, COM 0.029 below the flange [NUS].  Inertia: estimate (solid disc
         r 0.04 h 0.03); no source gives one. -->
    <inertial>
      <origin xyz="0 0 -0.029"/>
      <mass value="0.24"/>
      <inertia ixx="1.1e-4" ixy="0" ixz="0" iyy="1.1e-4" iyz="0" izz="1.9e-4"/>
    </inertial>
    <!-- Flange disc r 0.04 h 0.03 behind the flange face (estimate, from the [OHRP]
         link7 radius).  [OHRP]'s link7 body is its sample gripper, which would stick
         0.09 m past the flange into the space of whatever tool the user mounts. -->
    <visual><origin xyz="0 0 -0.015"/><geometry><cylinder radius="0.04" length="0.03"/></geometry><material name="pa10_dark"/></visual>
    <collision name="link7_flange"><origin xyz="0 0 -0.015"/><geometry><cylinder radius="0.04" length="0.03"/></geometry></collision>
  </link>

  <!-- Named tool frame on the flange.  The tool tip offset is set by the software. -->
  <joint name="tool_joint" type="fixed">
    <parent link="link7"/>
    <child link="tool_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tool_link"/>
</robot>
