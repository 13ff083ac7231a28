<?xml version="1.0"?>
<!--
  car_chassis: the chassis of a compact front-wheel-drive car, without its
  powertrain yet (the first step of the global car model, issue 6): a rigid
  body on four simple suspensions, a wheel with a slip-based tire on each.

  Axes: x forward, y left, z up. The body frame lies on the road plane at
  the zero configuration, midway between the axles; the front axle is at
  x = +1.275, the rear at x = -1.275. The root is a free body (6 DOF): no
  world link. The road is the run's ground plane (sidcar run options ground and slope);
  the tires find their contact from it (no wheel collision shapes).

  Numbers and where they come from (estimates of the class, not one car):
  - Geometry: wheelbase 2.55 m, track 1.48 m front and rear. Compact (B/C
    segment) cars have 2.50-2.65 m and 1.45-1.55 m (published dimensions of
    e.g. Peugeot 208: 2.54 m / 1.47 m, VW Polo 2.55-2.56 m / 1.46 m).
  - Mass: the car without powertrain is 1118 kg: body 950 kg (body in
    white about 300 kg, closures, glass, trim, seats, electrics, exhaust,
    fuel and a driver), four unsprung corners 168 kg. With the 150 kg
    powertrain of vehicles/mount_rig.urdf that is 1268 kg, the curb mass of
    a compact car with a driver (1150-1350 kg).
  - Body centre of mass 0.04 m ahead of mid-wheelbase and 0.61 m above the
    body frame (0.595 m over the road once settled on its tires): without
    the engine the body is close to 50/50; the whole chassis settles with
    its centre of mass about 0.55 m over the road (passenger cars 0.50-0.60
    m, Heydinger et al., "Measured vehicle inertial parameters - NHTSA's
    data through November 1998", SAE 1999-01-1336).
  - Body inertia about its COM (kg m^2): roll 380, pitch 1350, yaw 1500.
    Measured whole-car values of cars of this size (the same NHTSA data)
    are about 450-550 / 1800-2100 / 2000-2300 for 1250-1350 kg; the
    powertrain (about 150 kg near the front axle) and the unsprung masses
    (at 1.275 m from the COM) make up roughly 500 kg m^2 of pitch and yaw and
    100 in roll, hence the lower values for the body alone.
  - Unsprung corners: front carrier 28 kg (knuckle, hub bearing, brake disc
    and caliper, half the lower arm, strut and half-shaft), rear 22 kg
    (hub, brake, a share of the twist beam); wheel and tire 17 kg (a
    205/55 R16 on a steel or alloy 16" rim, 15-20 kg) with spin inertia
    0.85 kg m^2 and 0.50 about a diameter (0.7-1.0 kg m^2 for this size).
  - Springs: wheel rates 22 kN/m front and 20 kN/m rear, chosen for the
    complete car (corner sprung masses about 320 kg front, 230 kg rear:
    body frequencies 1.3 and 1.5 Hz, the usual 1.1-1.5 Hz of passenger
    cars). Without the powertrain the car rides high at the front; the
    free lengths (the SID `offset`) are set so that this chassis alone
    settles near the zero configuration. The spring is SID with a small
    loss factor 0.05 (coil spring and top-mount rubber), omega_1 = 2 1/s,
    on the tangent stiffness (stiffness="tangent": the rebound stop is
    engaged at the free length, x = 0, so the default secant through
    spl(0) would count its force: several times k).
    Progressive stops: bump stop after 70 mm of wheel travel in
    compression from the design position, rebound stop after 90 mm of
    extension, each c d^2 with c = 1.25e7 N/m^2 at the wheel (5 kN 20 mm
    into the stop, the order of polyurethane jounce bumpers).
  - Shock absorbers: URDF <dynamics damping>, linear, 1800 N s/m front and
    1500 rear at the wheel (about 0.3 of critical for the complete car:
    2 zeta sqrt(k m)); a force-velocity curve comes with the real
    suspensions.
  - Each corner is a trailing arm of length l = 0.45 m (pivot on the body,
    0.45 m ahead of the wheel centre, at its height; axis y; the arm's
    joint angle is positive in bump). At the wheel centre the arm turns
    the wheel-side numbers into torsion: k_theta = k l^2, c_theta = c l^2,
    stop gaps d / l and stop coefficients c l^3, the offset -F0 / (k l)
    with F0 the static spring load of this chassis. The revolute limits
    (-0.30 / +0.25 rad) are hard ends beyond the stops.
  - Tires: the defaults of docs/tire.md (205/55 R16: radius 0.30 m, kz
    200 kN/m, mu 1, cx 20, cy 10, sigma 0.3 / 0.5 m, rolling 0.01) with
    damping_x = 1500 N s/m for standstill damping.

  PLACEHOLDER suspension kinematics: a rigid trailing arm per corner
  (the wheel carrier) with the spring and damper on its pivot; no camber,
  toe or roll-centre kinematics, no anti-dive design, no bushings. The
  real front McPherson strut and rear twist beam (issue 6) replace it, and
  so will steering, the powertrain with clutch, gearbox, differential and
  half-shafts. A prismatic carrier along the body's z (the simplest
  placeholder) is not used: ODE's dJointGetSliderPositionRate leaves out
  the rotation term, so the joint damping and the SID rate of a slider
  between bodies whose centres of mass are apart across the axis are
  wrong while the body pitches or rolls, and the car's pitch mode grew
  unstably (1.5 Hz, x1.7 a second). The wheels turn freely on their hub
  bearings (no brakes: a braked wheel is a hub with <dynamics friction>,
  as tests/sim/car_chassis_test.c does).
-->
<robot name="car_chassis" xmlns:sidcar="https://sidcar.dev/urdf">
  <material name="body_blue"><color rgba="0.20 0.35 0.60 1"/></material>
  <material name="steel"><color rgba="0.55 0.56 0.58 1"/></material>
  <material name="tire_black"><color rgba="0.08 0.08 0.08 1"/></material>

  <!-- The car body: one rigid body (the root, free). -->
  <link name="body">
    <inertial>
      <origin xyz="0.04 0 0.61"/>
      <mass value="950"/>
      <inertia ixx="380" ixy="0" ixz="0" iyy="1350" iyz="0" izz="1500"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0.55"/>
      <geometry><box size="3.9 1.70 0.60"/></geometry>
      <material name="body_blue"/>
    </visual>
    <visual>
      <origin xyz="-0.25 0 1.10"/>
      <geometry><box size="2.0 1.45 0.50"/></geometry>
      <material name="body_blue"/>
    </visual>
  </link>

  <!-- Corner FL (front): trailing arm (the wheel carrier) on a pivot ahead of the wheel, wheel. -->
  <joint name="susp_fl" type="revolute">
    <parent link="body"/>
    <child link="carrier_fl"/>
    <origin xyz="1.725 0.740 0.300"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.30" upper="0.25" effort="100000" velocity="10"/>
    <dynamics damping="364.50"/>
  </joint>
  <link name="carrier_fl">
    <inertial>
      <origin xyz="-0.450 0 0"/>
      <mass value="28"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.30" iyz="0" izz="0.35"/>
    </inertial>
    <visual>
      <origin xyz="-0.225 -0.14 0"/>
      <geometry><box size="0.530 0.06 0.08"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="hub_fl" type="continuous">
    <parent link="carrier_fl"/>
    <child link="wheel_fl"/>
    <origin xyz="-0.450 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_fl">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="17"/>
      <inertia ixx="0.50" ixy="0" ixz="0" iyy="0.85" iyz="0" izz="0.50"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.30" length="0.205"/></geometry>
      <material name="tire_black"/>
    </visual>
  </link>
  <sidcar:sid joint="susp_fl" name="spring_fl" k="4455.0" offset="-0.24272" loss="0.05" scheme="tracking" omega1="2" stiffness="tangent">
    <stop side="compression" gap="0.39828" coef="1.139e+06" exp="2"/>
    <stop side="rebound" gap="-0.04272" coef="1.139e+06" exp="2"/>
  </sidcar:sid>
  <sidcar:tire name="tire_fl" joint="hub_fl" radius="0.30" kz="2e5" cz="200"
               mu="1.0" cx="20" cy="10" sigma_x="0.3" sigma_y="0.5"
               damping_x="1500" rolling="0.01"/>

  <!-- Corner FR (front): trailing arm (the wheel carrier) on a pivot ahead of the wheel, wheel. -->
  <joint name="susp_fr" type="revolute">
    <parent link="body"/>
    <child link="carrier_fr"/>
    <origin xyz="1.725 -0.740 0.300"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.30" upper="0.25" effort="100000" velocity="10"/>
    <dynamics damping="364.50"/>
  </joint>
  <link name="carrier_fr">
    <inertial>
      <origin xyz="-0.450 0 0"/>
      <mass value="28"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.30" iyz="0" izz="0.35"/>
    </inertial>
    <visual>
      <origin xyz="-0.225 0.14 0"/>
      <geometry><box size="0.530 0.06 0.08"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="hub_fr" type="continuous">
    <parent link="carrier_fr"/>
    <child link="wheel_fr"/>
    <origin xyz="-0.450 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_fr">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="17"/>
      <inertia ixx="0.50" ixy="0" ixz="0" iyy="0.85" iyz="0" izz="0.50"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.30" length="0.205"/></geometry>
      <material name="tire_black"/>
    </visual>
  </link>
  <sidcar:sid joint="susp_fr" name="spring_fr" k="4455.0" offset="-0.24272" loss="0.05" scheme="tracking" omega1="2" stiffness="tangent">
    <stop side="compression" gap="0.39828" coef="1.139e+06" exp="2"/>
    <stop side="rebound" gap="-0.04272" coef="1.139e+06" exp="2"/>
  </sidcar:sid>
  <sidcar:tire name="tire_fr" joint="hub_fr" radius="0.30" kz="2e5" cz="200"
               mu="1.0" cx="20" cy="10" sigma_x="0.3" sigma_y="0.5"
               damping_x="1500" rolling="0.01"/>

  <!-- Corner RL (rear): trailing arm (the wheel carrier) on a pivot ahead of the wheel, wheel. -->
  <joint name="susp_rl" type="revolute">
    <parent link="body"/>
    <child link="carrier_rl"/>
    <origin xyz="-0.825 0.740 0.300"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.30" upper="0.25" effort="100000" velocity="10"/>
    <dynamics damping="303.75"/>
  </joint>
  <link name="carrier_rl">
    <inertial>
      <origin xyz="-0.450 0 0"/>
      <mass value="22"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.30" iyz="0" izz="0.35"/>
    </inertial>
    <visual>
      <origin xyz="-0.225 -0.14 0"/>
      <geometry><box size="0.530 0.06 0.08"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="hub_rl" type="continuous">
    <parent link="carrier_rl"/>
    <child link="wheel_rl"/>
    <origin xyz="-0.450 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_rl">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="17"/>
      <inertia ixx="0.50" ixy="0" ixz="0" iyy="0.85" iyz="0" izz="0.50"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.30" length="0.205"/></geometry>
      <material name="tire_black"/>
    </visual>
  </link>
  <sidcar:sid joint="susp_rl" name="spring_rl" k="4050.0" offset="-0.25075" loss="0.05" scheme="tracking" omega1="2" stiffness="tangent">
    <stop side="compression" gap="0.40631" coef="1.139e+06" exp="2"/>
    <stop side="rebound" gap="-0.05075" coef="1.139e+06" exp="2"/>
  </sidcar:sid>
  <sidcar:tire name="tire_rl" joint="hub_rl" radius="0.30" kz="2e5" cz="200"
               mu="1.0" cx="20" cy="10" sigma_x="0.3" sigma_y="0.5"
               damping_x="1500" rolling="0.01"/>

  <!-- Corner RR (rear): trailing arm (the wheel carrier) on a pivot ahead of the wheel, wheel. -->
  <joint name="susp_rr" type="revolute">
    <parent link="body"/>
    <child link="carrier_rr"/>
    <origin xyz="-0.825 -0.740 0.300"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.30" upper="0.25" effort="100000" velocity="10"/>
    <dynamics damping="303.75"/>
  </joint>
  <link name="carrier_rr">
    <inertial>
      <origin xyz="-0.450 0 0"/>
      <mass value="22"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.30" iyz="0" izz="0.35"/>
    </inertial>
    <visual>
      <origin xyz="-0.225 0.14 0"/>
      <geometry><box size="0.530 0.06 0.08"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="hub_rr" type="continuous">
    <parent link="carrier_rr"/>
    <child link="wheel_rr"/>
    <origin xyz="-0.450 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_rr">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="17"/>
      <inertia ixx="0.50" ixy="0" ixz="0" iyy="0.85" iyz="0" izz="0.50"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.30" length="0.205"/></geometry>
      <material name="tire_black"/>
    </visual>
  </link>
  <sidcar:sid joint="susp_rr" name="spring_rr" k="4050.0" offset="-0.25075" loss="0.05" scheme="tracking" omega1="2" stiffness="tangent">
    <stop side="compression" gap="0.40631" coef="1.139e+06" exp="2"/>
    <stop side="rebound" gap="-0.05075" coef="1.139e+06" exp="2"/>
  </sidcar:sid>
  <sidcar:tire name="tire_rr" joint="hub_rr" radius="0.30" kz="2e5" cz="200"
               mu="1.0" cx="20" cy="10" sigma_x="0.3" sigma_y="0.5"
               damping_x="1500" rolling="0.01"/>

</robot>
