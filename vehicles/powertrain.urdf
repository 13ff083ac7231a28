<?xml version="1.0"?>
<!--
  powertrain: a transverse 1.4 l inline-4 petrol engine with its gearbox
  housing on four SID mounts on a car body that is clamped to the ground, as
  a real mechanism: block, crankshaft with flywheel and ring gear, four
  con-rods, four pistons; each slider-crank closed by a revolute loop joint
  (the piston pin). The sidcar:engine element puts the gas forces on the
  pistons and their reaction on the cylinder head, the starter and friction
  torques between crank and block. Scenarios: engine_start.yaml,
  engine_stop.yaml, idle_load.yaml. docs/engine.md.

  Axes: x forward, y left along the crank (cylinder 1 at +y, the timing
  side; gearbox and flywheel at -y), z up; cylinders vertical. The block
  link frame is at the crank centre, 0.35 m above the body frame. At the
  zero configuration (crank angle 0) cylinder 1 is at its firing TDC.

  Numbers and where they come from:
  - Bore x stroke 76.5 x 75.6 mm, 1390 cm^3, compression 10.5:1: the VW
    EA111 1.4 16V (BCA/BUD) data sheet figures. Con-rod 136 mm pin to pin
    (lambda = r/l = 0.278; passenger-car petrol engines have lambda 0.25 to
    0.33, Koehler/Flierl, Verbrennungsmotoren, ch. 3). Bore spacing 82 mm
    (EA111).
  - Piston with pin and rings 0.30 kg, con-rod 0.45 kg with its centre of
    mass 41 mm from the big end (about 0.3 l) and I = 1.75e-3 kg m^2 about
    it (two-mass equivalence m a b = 0.45 x 0.041 x 0.095): the range of
    cast pistons and forged rods of 75-80 mm bore engines (Koehler/Flierl
    tables; MAHLE Pistons and engine testing, 2nd ed., ch. 1).
  - Crankshaft 11 kg, Iyy 0.018 kg m^2 (five main bearings, eight
    counterweights: balanced, its centre of mass on the axis); flywheel
    8 kg, 280 mm, Iyy 0.09 kg m^2 (solid disc m R^2/2 = 0.078 plus the rim);
    ring gear 132 teeth, 1.5 kg at 138 mm radius, Iyy 0.029 kg m^2. The
    crank-axis inertia 0.137 kg m^2 plus the rods' rotating share is the
    usual 0.12-0.18 kg m^2 of a 1.4 l engine with a single-mass flywheel.
  - Powertrain 150 kg in all (engine about 105 kg, gearbox 45 kg): the
    block with head, gearbox housing and its contents is 150 - 23.5 =
    126.5 kg, its centre of mass 0.10 m towards the gearbox and 0.10 m above
    the crank; inertias as in mount_rig.urdf (60% of a solid box) less the
    moving parts.
  - Mounts: engine-side and gearbox-side mounts on top carry the weight
    (150-250 N/mm vertical, about half of it across), a front roll
    restrictor and a rear torque rod (100-200 N/mm along the rod, soft
    across) react the engine torque; progressive stops 4-8 mm free travel
    then 5e8 N/m^2 x d^2; loss factor tg(phi) 0.15 and omega_1 = omega_2 =
    2 1/s, as mount_rig.urdf argues. The top mounts' frames are turned
    upside down (rpy pi 0 0), so z is positive in compression.
-->
<robot name="powertrain" xmlns:sidcar="https://sidcar.dev/urdf">
  <material name="body_grey"><color rgba="0.45 0.47 0.50 1"/></material>
  <!-- The block is drawn translucent so the crank, rods and pistons show. -->
  <material name="block_red"><color rgba="0.70 0.18 0.15 0.35"/></material>
  <material name="alu"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="steel"><color rgba="0.35 0.36 0.38 1"/></material>
  <material name="rubber"><color rgba="0.10 0.10 0.10 1"/></material>

  <link name="world"/>

  <!-- The car body around the engine bay, clamped to the ground. -->
  <link name="body">
    <inertial>
      <origin xyz="0 0 0.3"/>
      <mass value="300"/>
      <inertia ixx="30" ixy="0" ixz="0" iyy="20" iyz="0" izz="40"/>
    </inertial>
    <visual>
      <origin xyz="0 0.38 0.36"/>
      <geometry><box size="0.12 0.12 0.60"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual>
      <origin xyz="0 -0.45 0.35"/>
      <geometry><box size="0.12 0.12 0.58"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.03"/>
      <geometry><box size="1.0 1.2 0.06"/></geometry>
      <material name="body_grey"/>
    </visual>
  </link>
  <joint name="body_clamp" type="fixed">
    <parent link="world"/>
    <child link="body"/>
  </joint>

  <!-- Block, head and gearbox housing: one rigid body. -->
  <link name="block">
    <inertial>
      <origin xyz="0.0 -0.10 0.10"/>
      <mass value="126.5"/>
      <inertia ixx="5.6" ixy="0" ixz="0.35" iyy="3.9" iyz="0" izz="4.8"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0 0.14"/>
      <geometry><box size="0.30 0.40 0.44"/></geometry>
      <material name="block_red"/>
    </visual>
    <visual>
      <origin xyz="0 -0.36 0.0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.19" length="0.24"/></geometry>
      <material name="alu"/>
    </visual>
  </link>
  <joint name="block_free" type="floating">
    <parent link="body"/>
    <child link="block"/>
    <origin xyz="0 0 0.35"/>
  </joint>

  <!-- Crankshaft, flywheel and ring gear: one body on the main bearings. -->
  <link name="crankshaft">
    <inertial>
      <mass value="11"/>
      <inertia ixx="0.15" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.15"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.025" length="0.42"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="crank" type="continuous">
    <parent link="block"/>
    <child link="crankshaft"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="flywheel">
    <inertial>
      <mass value="8"/>
      <inertia ixx="0.046" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.046"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.14" length="0.025"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="flywheel_bolts" type="fixed">
    <parent link="crankshaft"/>
    <child link="flywheel"/>
    <origin xyz="0 -0.23 0"/>
  </joint>
  <link name="ring_gear">
    <inertial>
      <mass value="1.5"/>
      <inertia ixx="0.0145" ixy="0" ixz="0" iyy="0.029" iyz="0" izz="0.0145"/>
    </inertial>
  </link>
  <joint name="ring_gear_shrink" type="fixed">
    <parent link="flywheel"/>
    <child link="ring_gear"/>
    <origin xyz="0 -0.005 0"/>
  </joint>

  <!-- Cylinder 1: crank pin up (TDC) at crank angle 0. -->
  <link name="rod1">
    <inertial>
      <origin xyz="0 0 0.041"/>
      <mass value="0.45"/>
      <inertia ixx="1.8e-3" ixy="0" ixz="0" iyy="1.75e-3" iyz="0" izz="1.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.068"/>
      <geometry><box size="0.022 0.018 0.136"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="crank_pin1" type="continuous">
    <parent link="crankshaft"/>
    <child link="rod1"/>
    <origin xyz="0 0.123 0.0378"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="piston1">
    <inertial>
      <mass value="0.30"/>
      <inertia ixx="2.4e-4" ixy="0" ixz="0" iyy="2.4e-4" iyz="0" izz="2.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.038" length="0.05"/></geometry>
      <material name="alu"/>
    </visual>
  </link>
  <joint name="bore1" type="prismatic">
    <parent link="block"/>
    <child link="piston1"/>
    <origin xyz="0 0.123 0.1738"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e5" velocity="50"/>
  </joint>
  <sidcar:loop name="piston_pin1" type="revolute" link1="rod1" link2="piston1" project="true">
    <origin xyz="0 0 0.136"/>
    <axis xyz="0 1 0"/>
  </sidcar:loop>
  <!-- Cylinder 2: crank pin down (BDC) at crank angle 0. -->
  <link name="rod2">
    <inertial>
      <origin xyz="0 0 0.041"/>
      <mass value="0.45"/>
      <inertia ixx="1.8e-3" ixy="0" ixz="0" iyy="1.75e-3" iyz="0" izz="1.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.068"/>
      <geometry><box size="0.022 0.018 0.136"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="crank_pin2" type="continuous">
    <parent link="crankshaft"/>
    <child link="rod2"/>
    <origin xyz="0 0.041 -0.0378"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="piston2">
    <inertial>
      <mass value="0.30"/>
      <inertia ixx="2.4e-4" ixy="0" ixz="0" iyy="2.4e-4" iyz="0" izz="2.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.038" length="0.05"/></geometry>
      <material name="alu"/>
    </visual>
  </link>
  <joint name="bore2" type="prismatic">
    <parent link="block"/>
    <child link="piston2"/>
    <origin xyz="0 0.041 0.0982"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e5" velocity="50"/>
  </joint>
  <sidcar:loop name="piston_pin2" type="revolute" link1="rod2" link2="piston2" project="true">
    <origin xyz="0 0 0.136"/>
    <axis xyz="0 1 0"/>
  </sidcar:loop>
  <!-- Cylinder 3: crank pin down (BDC) at crank angle 0. -->
  <link name="rod3">
    <inertial>
      <origin xyz="0 0 0.041"/>
      <mass value="0.45"/>
      <inertia ixx="1.8e-3" ixy="0" ixz="0" iyy="1.75e-3" iyz="0" izz="1.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.068"/>
      <geometry><box size="0.022 0.018 0.136"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="crank_pin3" type="continuous">
    <parent link="crankshaft"/>
    <child link="rod3"/>
    <origin xyz="0 -0.041 -0.0378"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="piston3">
    <inertial>
      <mass value="0.30"/>
      <inertia ixx="2.4e-4" ixy="0" ixz="0" iyy="2.4e-4" iyz="0" izz="2.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.038" length="0.05"/></geometry>
      <material name="alu"/>
    </visual>
  </link>
  <joint name="bore3" type="prismatic">
    <parent link="block"/>
    <child link="piston3"/>
    <origin xyz="0 -0.041 0.0982"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e5" velocity="50"/>
  </joint>
  <sidcar:loop name="piston_pin3" type="revolute" link1="rod3" link2="piston3" project="true">
    <origin xyz="0 0 0.136"/>
    <axis xyz="0 1 0"/>
  </sidcar:loop>
  <!-- Cylinder 4: crank pin up (TDC) at crank angle 0. -->
  <link name="rod4">
    <inertial>
      <origin xyz="0 0 0.041"/>
      <mass value="0.45"/>
      <inertia ixx="1.8e-3" ixy="0" ixz="0" iyy="1.75e-3" iyz="0" izz="1.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.068"/>
      <geometry><box size="0.022 0.018 0.136"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="crank_pin4" type="continuous">
    <parent link="crankshaft"/>
    <child link="rod4"/>
    <origin xyz="0 -0.123 0.0378"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="piston4">
    <inertial>
      <mass value="0.30"/>
      <inertia ixx="2.4e-4" ixy="0" ixz="0" iyy="2.4e-4" iyz="0" izz="2.2e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.012"/>
      <geometry><cylinder radius="0.038" length="0.05"/></geometry>
      <material name="alu"/>
    </visual>
  </link>
  <joint name="bore4" type="prismatic">
    <parent link="block"/>
    <child link="piston4"/>
    <origin xyz="0 -0.123 0.1738"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e5" velocity="50"/>
  </joint>
  <sidcar:loop name="piston_pin4" type="revolute" link1="rod4" link2="piston4" project="true">
    <origin xyz="0 0 0.136"/>
    <axis xyz="0 1 0"/>
  </sidcar:loop>


  <!-- Engine-side mount, on top at the timing end. -->
  <sidcar:bushing name="mount_engine" link1="body" link2="block">
    <origin xyz="0 0.38 0.66" rpy="3.14159265358979 0 0"/>
    <channel axis="x" k="8e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="y" k="1e5" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="z" k="2e5" loss="0.15" scheme="tracking" omega1="2">
      <stop side="compression" gap="0.006" coef="5e8" exp="2"/>
      <stop side="rebound" gap="0.008" coef="5e8" exp="2"/>
    </channel>
    <channel axis="rx ry rz" k="150" loss="0.15" scheme="tracking" omega1="2"/>
  </sidcar:bushing>

  <!-- Gearbox-side mount, on top of the gearbox housing. -->
  <sidcar:bushing name="mount_gearbox" link1="body" link2="block">
    <origin xyz="0 -0.45 0.64" rpy="3.14159265358979 0 0"/>
    <channel axis="x" k="7e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="y" k="9e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="z" k="1.8e5" loss="0.15" scheme="tracking" omega1="2">
      <stop side="compression" gap="0.006" coef="5e8" exp="2"/>
      <stop side="rebound" gap="0.008" coef="5e8" exp="2"/>
    </channel>
    <channel axis="rx ry rz" k="150" loss="0.15" scheme="tracking" omega1="2"/>
  </sidcar:bushing>

  <!-- Front roll restrictor, low at the front: stiff fore-aft. -->
  <sidcar:bushing name="mount_front" link1="body" link2="block">
    <origin xyz="0.30 -0.05 0.25"/>
    <channel axis="x" k="1.0e5" loss="0.15" scheme="tracking" omega1="2">
      <stop side="compression" gap="0.005" coef="5e8" exp="2"/>
      <stop side="rebound" gap="0.005" coef="5e8" exp="2"/>
    </channel>
    <channel axis="y z" k="1e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="rx ry rz" k="30" loss="0.15" scheme="tracking" omega1="2"/>
  </sidcar:bushing>

  <!-- Torque rod at the rear bottom: stiff along the rod (x). -->
  <sidcar:bushing name="mount_torque_rod" link1="body" link2="block">
    <origin xyz="-0.36 -0.05 0.22"/>
    <channel axis="x" k="1.5e5" loss="0.15" scheme="tracking" omega1="2">
      <stop side="compression" gap="0.004" coef="5e8" exp="2"/>
      <stop side="rebound" gap="0.004" coef="5e8" exp="2"/>
    </channel>
    <channel axis="y z" k="1e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="rx ry rz" k="30" loss="0.15" scheme="tracking" omega1="2"/>
  </sidcar:bushing>

  <!-- The engine: gas forces on the four pistons (cylinder 1 first),
       starter and friction on the crank. Geometry as above; thermodynamics,
       friction (Heywood, Internal Combustion Engine Fundamentals, eq. 13.15:
       fmep = 0.97 + 0.15 N + 0.05 N^2 bar, N in 1000 rpm), starter (1.2 kW
       class: 11 N m stall at the pinion, 3000 rpm free, 132/11 teeth) and
       governor (idle 800 rpm) are the defaults, sources in docs/engine.md. -->
  <sidcar:engine name="engine" model="multibody" crank="crank" pistons="bore1 bore2 bore3 bore4"
                 firing_order="1 3 4 2"
                 bore="0.0765" stroke="0.0756" conrod="0.136"
                 compression_ratio="10.5"
                 starter_ratio="12" idle_speed="83.776"/>
</robot>
