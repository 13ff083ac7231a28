<?xml version="1.0"?>
<!--
  mount_rig: a transverse 4-cylinder powertrain (engine + gearbox, 150 kg) on
  three SID mounts on a rigid frame that stands on a vertical shaker.

  Axes: x forward, y left (along the crank), z up. The block's centre of
  mass is 0.50 m above the frame origin.

  Numbers and where they come from:
  - Mass 150 kg: a 1.4-1.6 l inline-4 with a manual transaxle, filled
    (engine about 105 kg, gearbox about 45 kg).
  - Inertia about the COM (kg m^2): roll (x) 6.5, pitch about the crank (y)
    4.5, yaw (z) 5.5, with a small xz product 0.4. A solid box of 150 kg and
    0.5 x 0.7 x 0.6 m would give 10.6 / 7.6 / 9.3; the real mass is
    concentrated around the crank and the cylinder block, so roughly 60% of
    the box values is used, the order of published powertrain data for
    compact cars (5 to 8 kg m^2 in roll).
  - Mounts: the usual three-point "pendulum" layout of a transverse FWD
    powertrain: an engine-side and a gearbox-side mount on top, near the
    torque-roll axis, carrying the weight, and a torque rod at the rear
    bottom that reacts the drive torque. Static stiffnesses of compact-car
    rubber mounts: 150-250 N/mm vertical, about half of that lateral and
    fore-aft; torque rod 100-200 N/mm axial. Each mount has progressive
    stops (free travel 6-8 mm, then c d^2 with c = 5e8 N/m^2: about 2 kN
    2 mm into a stop). Rubber loss factor tg(phi) = 0.15 (natural rubber,
    tan delta 0.1-0.2); omega_1 = omega_2 = 2 1/s, 2-6 % of the rigid-body
    modes (5-20 Hz).
  - Mount frames on top are turned upside down (rpy pi 0 0) so that their
    z channel is positive in compression: the curve's compression stop is
    then the bump stop.
-->
<robot name="mount_rig" xmlns:sidcar="https://sidcar.dev/urdf">
  <material name="frame_grey"><color rgba="0.45 0.47 0.50 1"/></material>
  <material name="block_red"><color rgba="0.70 0.18 0.15 1"/></material>
  <material name="gearbox_alu"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="rubber"><color rgba="0.10 0.10 0.10 1"/></material>

  <link name="world"/>

  <!-- The rigid frame, moved vertically by the shaker. -->
  <link name="frame">
    <inertial>
      <origin xyz="0 0 0.3"/>
      <mass value="40"/>
      <inertia ixx="2.0" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="3.0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03"/>
      <geometry><box size="0.9 1.1 0.06"/></geometry>
      <material name="frame_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0.38 0.34"/>
      <geometry><box size="0.12 0.12 0.74"/></geometry>
      <material name="frame_grey"/>
    </visual>
    <visual>
      <origin xyz="0 -0.45 0.33"/>
      <geometry><box size="0.12 0.12 0.72"/></geometry>
      <material name="frame_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.36 0 0.13"/>
      <geometry><box size="0.10 0.10 0.26"/></geometry>
      <material name="frame_grey"/>
    </visual>
  </link>

  <joint name="shaker" type="prismatic">
    <parent link="world"/>
    <child link="frame"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="100000" velocity="10"/>
  </joint>

  <!-- Engine and gearbox: one rigid block. -->
  <link name="block">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="150"/>
      <inertia ixx="6.5" ixy="0" ixz="0.4" iyy="4.5" iyz="0" izz="5.5"/>
    </inertial>
    <visual>
      <origin xyz="0 0.08 0.02"/>
      <geometry><box size="0.42 0.52 0.50"/></geometry>
      <material name="block_red"/>
    </visual>
    <visual>
      <origin xyz="0 -0.30 -0.04" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.19" length="0.22"/></geometry>
      <material name="gearbox_alu"/>
    </visual>
    <visual>
      <origin xyz="-0.16 0 -0.22" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.03" length="0.20"/></geometry>
      <material name="rubber"/>
    </visual>
  </link>

  <joint name="block_free" type="floating">
    <parent link="frame"/>
    <child link="block"/>
    <origin xyz="0 0 0.5"/>
  </joint>

  <sidcar:drive joint="shaker"/>

  <!-- Engine-side mount, on top, carries about half the weight. -->
  <sidcar:bushing name="mount_engine" link1="frame" link2="block">
    <origin xyz="0 0.38 0.71" rpy="3.14159265358979 0 0"/>
    <channel axis="x" k="8e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="y" k="1e5" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="z" k="2e5" loss="0.15" scheme="tracking" omega1="2">
      <stop side="compression" gap="0.006" coef="5e8" exp="2"/>
      <stop side="rebound" gap="0.008" coef="5e8" exp="2"/>
    </channel>
    <channel axis="rx ry rz" k="150" loss="0.15" scheme="tracking" omega1="2"/>
  </sidcar:bushing>

  <!-- Gearbox-side mount, on top. -->
  <sidcar:bushing name="mount_gearbox" link1="frame" link2="block">
    <origin xyz="0 -0.45 0.69" rpy="3.14159265358979 0 0"/>
    <channel axis="x" k="7e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="y" k="9e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="z" k="1.8e5" loss="0.15" scheme="tracking" omega1="2">
      <stop side="compression" gap="0.006" coef="5e8" exp="2"/>
      <stop side="rebound" gap="0.008" coef="5e8" exp="2"/>
    </channel>
    <channel axis="rx ry rz" k="150" loss="0.15" scheme="tracking" omega1="2"/>
  </sidcar:bushing>

  <!-- Torque rod at the rear bottom: stiff along the rod (x), soft across. -->
  <sidcar:bushing name="mount_torque_rod" link1="frame" link2="block">
    <origin xyz="-0.36 0 0.27"/>
    <channel axis="x" k="1.5e5" loss="0.15" scheme="tracking" omega1="2">
      <stop side="compression" gap="0.004" coef="5e8" exp="2"/>
      <stop side="rebound" gap="0.004" coef="5e8" exp="2"/>
    </channel>
    <channel axis="y z" k="1e4" loss="0.15" scheme="tracking" omega1="2"/>
    <channel axis="rx ry rz" k="30" loss="0.15" scheme="tracking" omega1="2"/>
  </sidcar:bushing>
</robot>
