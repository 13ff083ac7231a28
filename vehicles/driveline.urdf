<?xml version="1.0"?>
<!--
  driveline: the SID paper's "driveline model" (section 4.2, Figure 11) of a
  compact front-wheel-drive car in 1st gear: engine rotating parts with a
  centrifugal pendulum absorber on the flywheel, clutch damper, gearbox,
  final drive and differential, half-shafts, wheels, tires, and the vehicle
  as two big flywheels. docs/driveline.md explains the model and results.

  Layout: a torsional schematic. Every shaft turns about z (the car's
  lateral axis) and the gear housing is the world, so gravity (-z) acts
  along the axes and does no work. The gearbox output and the
  differential sit on their own parallel axes (centre distances 70 mm and
  170 mm) because a gear mesh needs two axes (ODE's parallel-axes
  transmission joint).

  Numbers and where they come from (a 1.4 l petrol inline-4, 5-speed
  manual transaxle, 195/65 R15 tires, 1300 kg with driver):
  - crank: crankshaft, pulley and the rotating share of the con-rods,
    J = 0.05 kg m^2 (12 kg); flywheel with clutch cover and pressure plate,
    J = 0.12 kg m^2 (11 kg): a single-mass flywheel of a 1.4 l engine is
    0.08-0.12 kg m^2, the clutch cover about 0.03. Engine side without the
    absorber 0.17 kg m^2.
  - centrifugal pendulum absorber: 4 steel rollers (0.6 kg, 30 mm dia x
    108 mm: I_c = m r^2 / 2 = 6.75e-5 kg m^2, radius of gyration
    rho = 10.6 mm) on pivots at R = 110 mm on the flywheel, each a compound
    pendulum with its centre of mass L from the pivot. In the frame turning
    with the flywheel at a steady rate W the centrifugal potential is
    -m W^2 R L cos(phi), so (I_c + m L^2) phi'' = -m R L W^2 sin(phi): the
    small-oscillation order is n = sqrt(R L / (L^2 + rho^2)). For n = 2,
    4 L^2 - R L + 4 rho^2 = 0, L = (R + sqrt(R^2 - 64 rho^2)) / 8
    = 22.5 mm. Pivot friction (rollers) as viscous damping 1.5e-3
    N m s/rad: damping ratio 1% at 1000 rpm, 0.25% at 4000 rpm. The 2.4 kg
    of pendulums add 0.045 kg m^2 locked (DMF absorbers carry 1-3 kg).
  - excitation (sidcar:crank_torque): mean torque from the run plus the
    4-cylinder's 2nd order: gas part gas_order2 x mean, with gas_order2 = 3
    (an assumption: order-2 gas torque amplitudes of 2-4 x the mean torque
    are usual for petrol 4-cylinders; issue 5's cylinder-pressure model
    will replace it), and the reciprocating masses' 2 m_osc r^2 w^2 in
    opposite phase, m_osc = 0.5 kg a cylinder (piston, pin, rings, a third
    of the con-rod), r = stroke / 2 = 37.8 mm (bore x stroke 76.5 x
    75.6 mm).
  - clutch disc + gearbox input shaft and its gears: 0.006 kg m^2 (disc
    0.003-0.005). Clutch damper 20 N m/deg = 1146 N m/rad (main stage of a
    single-mass-flywheel clutch disc: 10-30 N m/deg), loss 0.15 (its
    friction hysteresis), linear (its stops at about 8 deg are not
    reached below 160 N m).
  - 1st gear 3.455 (a 5-speed transaxle of this class: 3.3-3.8), output
    shaft with its gears and the final-drive pinion 0.003 kg m^2; final
    drive 3.944 (3.6-4.3); differential case, ring and side gears 0.03 kg
    m^2. The open differential is modelled as one ratio with both
    half-shafts on the differential case: in a straight line the two sides
    turn alike and the differential's own degree of freedom is not excited.
  - half-shafts: 6000 N m/rad each (a 24 mm solid steel shaft of 0.6 m is
    G pi d^4 / (32 l) = 4.3e3 N m/rad; with CV joints and the other side's
    shorter shaft, 4-10e3 are the published range), loss 0.05.
  - wheel with tire, brake disc and hub: 1.0 kg m^2 (15 inch, 0.8-1.2).
  - tire longitudinal: tread and carcass k_x = 2e5 N/m at r_dyn = 0.30 m:
    k_x r^2 = 1.8e4 N m/rad, loss 0.1 (rubber); plus the viscous damping of
    the slip: F = C_k (w r - v) / v gives c = C_k r^2 / v, with C_k = 6e4 N
    (about 17 x the wheel load of 3.5 kN) at v = 10 m/s: 540 N m s/rad, the
    one viscous element of the paper's model (URDF <dynamics damping>).
  - vehicle: m r_dyn^2 = 1300 x 0.30^2 = 117 kg m^2 at the driven axle,
    plus the two rear wheels (1.0 each): 119 kg m^2, as two flywheels of
    59.5 kg m^2, one behind each tire.
  - SID: omega_1 = 0.01 1/s and omega_2 = 8 1/s on every SID element, the
    paper's setting for this model (section 1: the engine torque rises
    quickly with the quickly mounting rpm of a steep downhill start).
-->
<robot name="driveline" xmlns:sidcar="https://sidcar.dev/urdf">
  <material name="steel"><color rgba="0.62 0.63 0.66 1"/></material>
  <material name="cast"><color rgba="0.35 0.36 0.38 1"/></material>
  <material name="alu"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="rubber"><color rgba="0.10 0.10 0.10 1"/></material>
  <material name="body"><color rgba="0.20 0.35 0.65 0.4"/></material>

  <link name="world"/>

  <!-- Engine rotating parts: crank + flywheel, one rigid body. -->
  <joint name="crank_bearing" type="continuous">
    <parent link="world"/>
    <child link="crank"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="crank">
    <inertial>
      <mass value="12"/>
      <inertia ixx="0.10" ixy="0" ixz="0" iyy="0.10" iyz="0" izz="0.05"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.05" length="0.40"/></geometry>
      <material name="cast"/>
    </visual>
  </link>
  <joint name="flywheel_bolts" type="fixed">
    <parent link="crank"/>
    <child link="flywheel"/>
    <origin xyz="0 0 -0.25"/>
  </joint>
  <link name="flywheel">
    <inertial>
      <mass value="11"/>
      <inertia ixx="0.065" ixy="0" ixz="0" iyy="0.065" iyz="0" izz="0.12"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.14" length="0.03"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <sidcar:crank_torque name="engine" joint="crank_bearing" cylinders="4"
                       gas_order2="3.0" osc_mass="0.5" crank_radius="0.0378"/>

  <!-- Centrifugal pendulum absorber, tuned to order 2 (see above). -->

  <joint name="cpva_pivot_1" type="continuous">
    <parent link="flywheel"/>
    <child link="pendulum_1"/>
    <origin xyz="0.110000 0.000000 0" rpy="0 0 0.000000000"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.0015"/>
  </joint>
  <link name="pendulum_1">
    <inertial>
      <origin xyz="0.0225 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="6.184e-4" ixy="0" ixz="0" iyy="6.184e-4" iyz="0" izz="6.75e-5"/>
    </inertial>
    <visual>
      <origin xyz="0.0225 0 0"/>
      <geometry><cylinder radius="0.015" length="0.108"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <joint name="cpva_pivot_2" type="continuous">
    <parent link="flywheel"/>
    <child link="pendulum_2"/>
    <origin xyz="0.000000 0.110000 0" rpy="0 0 1.570796327"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.0015"/>
  </joint>
  <link name="pendulum_2">
    <inertial>
      <origin xyz="0.0225 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="6.184e-4" ixy="0" ixz="0" iyy="6.184e-4" iyz="0" izz="6.75e-5"/>
    </inertial>
    <visual>
      <origin xyz="0.0225 0 0"/>
      <geometry><cylinder radius="0.015" length="0.108"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <joint name="cpva_pivot_3" type="continuous">
    <parent link="flywheel"/>
    <child link="pendulum_3"/>
    <origin xyz="-0.110000 0.000000 0" rpy="0 0 3.141592654"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.0015"/>
  </joint>
  <link name="pendulum_3">
    <inertial>
      <origin xyz="0.0225 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="6.184e-4" ixy="0" ixz="0" iyy="6.184e-4" iyz="0" izz="6.75e-5"/>
    </inertial>
    <visual>
      <origin xyz="0.0225 0 0"/>
      <geometry><cylinder radius="0.015" length="0.108"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <joint name="cpva_pivot_4" type="continuous">
    <parent link="flywheel"/>
    <child link="pendulum_4"/>
    <origin xyz="-0.000000 -0.110000 0" rpy="0 0 4.712388980"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.0015"/>
  </joint>
  <link name="pendulum_4">
    <inertial>
      <origin xyz="0.0225 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="6.184e-4" ixy="0" ixz="0" iyy="6.184e-4" iyz="0" izz="6.75e-5"/>
    </inertial>
    <visual>
      <origin xyz="0.0225 0 0"/>
      <geometry><cylinder radius="0.015" length="0.108"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <!-- Clutch disc and gearbox input shaft, on the clutch damper. -->
  <joint name="clutch_damper" type="continuous">
    <parent link="flywheel"/>
    <child link="gearbox_input"/>
    <origin xyz="0 0 -0.05"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="gearbox_input">
    <inertial>
      <mass value="3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.006"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.11" length="0.02"/></geometry>
      <material name="alu"/>
    </visual>
  </link>
  <sidcar:sid joint="clutch_damper" k="1146" loss="0.15" omega1="0.01" omega2="8"/>

  <!-- Gearbox output shaft (with the final-drive pinion), 70 mm off. -->
  <joint name="output_bearing" type="continuous">
    <parent link="world"/>
    <child link="gearbox_output"/>
    <origin xyz="-0.07 0 -0.35"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="gearbox_output">
    <inertial>
      <mass value="4"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.003"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
      <material name="alu"/>
    </visual>
  </link>
  <sidcar:gear name="first_gear" joint1="clutch_damper" joint2="output_bearing"
               ratio="-0.289435600578871"/>

  <!-- Differential (case, ring gear, side gears), 170 mm further. -->
  <joint name="diff_bearing" type="continuous">
    <parent link="world"/>
    <child link="differential"/>
    <origin xyz="-0.24 0 -0.35"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="differential">
    <inertial>
      <mass value="8"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.10" length="0.04"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <sidcar:gear name="final_drive" joint1="output_bearing" joint2="diff_bearing"
               ratio="-0.253549695740365"/>

  <!-- Half-shafts (SID torsion) to the wheels. -->
  <joint name="halfshaft_l" type="continuous">
    <parent link="differential"/>
    <child link="wheel_l"/>
    <origin xyz="0 0 0.7"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_l">
    <inertial>
      <mass value="20"/>
      <inertia ixx="0.55" ixy="0" ixz="0" iyy="0.55" iyz="0" izz="1.0"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.30" length="0.195"/></geometry>
      <material name="rubber"/>
    </visual>
  </link>
  <sidcar:sid joint="halfshaft_l" k="6000" loss="0.05" omega1="0.01" omega2="8"/>
  <joint name="halfshaft_r" type="continuous">
    <parent link="differential"/>
    <child link="wheel_r"/>
    <origin xyz="0 0 -0.7"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_r">
    <inertial>
      <mass value="20"/>
      <inertia ixx="0.55" ixy="0" ixz="0" iyy="0.55" iyz="0" izz="1.0"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.30" length="0.195"/></geometry>
      <material name="rubber"/>
    </visual>
  </link>
  <sidcar:sid joint="halfshaft_r" k="6000" loss="0.05" omega1="0.01" omega2="8"/>

  <!-- Tires (SID + viscous slip damping) to the vehicle flywheels. -->
  <joint name="tire_l" type="continuous">
    <parent link="wheel_l"/>
    <child link="vehicle_l"/>
    <origin xyz="0 0 0.15"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="540"/>
  </joint>
  <link name="vehicle_l">
    <inertial>
      <mass value="650"/>
      <inertia ixx="30" ixy="0" ixz="0" iyy="30" iyz="0" izz="59.5"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.45" length="0.05"/></geometry>
      <material name="body"/>
    </visual>
  </link>
  <sidcar:sid joint="tire_l" k="18000" loss="0.1" omega1="0.01" omega2="8"/>
  <joint name="tire_r" type="continuous">
    <parent link="wheel_r"/>
    <child link="vehicle_r"/>
    <origin xyz="0 0 -0.15"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="540"/>
  </joint>
  <link name="vehicle_r">
    <inertial>
      <mass value="650"/>
      <inertia ixx="30" ixy="0" ixz="0" iyy="30" iyz="0" izz="59.5"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.45" length="0.05"/></geometry>
      <material name="body"/>
    </visual>
  </link>
  <sidcar:sid joint="tire_r" k="18000" loss="0.1" omega1="0.01" omega2="8"/>
</robot>
