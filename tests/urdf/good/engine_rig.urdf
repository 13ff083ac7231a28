<?xml version="1.0"?>
<!-- Every sidcar: element on a small engine test rig, with a root link
     named 'world' (the fixed ground). DOF = 6 (engine, floating) + crank +
     cam + rod + piston + shaker table (1 each) - 3 (spherical loop)
     - 5 (revolute loop) = 3. -->
<robot name="engine_rig" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="world"/>
  <link name="bedplate">
    <inertial>
      <mass value="50"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <collision><geometry><box size="1 1 0.05"/></geometry></collision>
  </link>
  <joint name="bedplate_fix" type="fixed">
    <parent link="world"/>
    <child link="bedplate"/>
  </joint>
  <link name="engine">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="120"/>
      <inertia ixx="4" ixy="0" ixz="0" iyy="5" iyz="0" izz="6"/>
    </inertial>
    <visual><geometry><box size="0.6 0.5 0.5"/></geometry></visual>
  </link>
  <joint name="engine_free" type="floating">
    <origin xyz="0 0 0.5"/>
    <parent link="world"/>
    <child link="engine"/>
  </joint>
  <link name="crank">
    <inertial>
      <mass value="15"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="crank_bearing" type="continuous">
    <parent link="engine"/>
    <child link="crank"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="cam">
    <inertial>
      <mass value="3"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="cam_bearing" type="continuous">
    <origin xyz="0 0 0.3"/>
    <parent link="engine"/>
    <child link="cam"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="rod">
    <inertial>
      <origin xyz="0 0 0.075"/>
      <mass value="0.6"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="crank_pin" type="continuous">
    <origin xyz="0 0 0.04"/>
    <parent link="crank"/>
    <child link="rod"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="piston">
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="bore" type="prismatic">
    <origin xyz="0 0 0.19"/>
    <parent link="engine"/>
    <child link="piston"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="1e5" velocity="30"/>
  </joint>
  <link name="table">
    <inertial>
      <mass value="10"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>
    </inertial>
  </link>
  <joint name="shaker" type="prismatic">
    <origin xyz="2 0 0"/>
    <parent link="world"/>
    <child link="table"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.01" upper="0.01" effort="1e4" velocity="1"/>
  </joint>

  <!-- a torsional damper on the crank: a tabulated backbone -->
  <sidcar:sid joint="crank_bearing" name="crank_damper" offset="0.01"
              loss="0.3" omega1="2" omega2="0.5" scheme="paper">
    <table>-0.1 -60  0 0  0.05 20  0.1 60</table>
  </sidcar:sid>
  <!-- an axial SID on the piston with both stops, fixed damping stiffness -->
  <sidcar:sid joint="bore" k="1e4" loss="0.1" omega1="1"
              stiffness="fixed" ks="2e4">
    <stop side="compression" gap="0.01" coef="1e6"/>
    <stop side="rebound" gap="0.02" coef="2e6" exp="3"/>
  </sidcar:sid>
  <!-- three mounts to the ground ('world' is the root link here) and one to
       the bedplate, which is fixed to the world -->
  <sidcar:bushing name="mount_front" link1="world" link2="engine">
    <origin xyz="0.3 0.2 0.4" rpy="0 0 0.5"/>
    <channel axis="x y" k="2e5" loss="0.25" omega1="1"/>
    <channel axis="z" k="4e5" loss="0.25" omega1="1" stiffness="tangent"/>
    <channel axis="rx ry rz" k="1e3" loss="0.2" omega1="1"/>
  </sidcar:bushing>
  <sidcar:bushing name="mount_rear" link1="world" link2="engine">
    <origin xyz="-0.3 0 0.4"/>
    <channel axis="rz ry rx z y x" k="3e5" loss="0.25" omega1="1"/>
  </sidcar:bushing>
  <sidcar:bushing name="mount_side" link1="bedplate" link2="engine">
    <origin xyz="0 -0.3 0.45"/>
    <channel axis="x y z" loss="0.3" omega1="1">
      <table>-0.01 -3000 0 0 0.01 3000 0.02 9000</table>
    </channel>
    <channel axis="rx ry rz" k="800" loss="0.2" omega1="1"/>
  </sidcar:bushing>
  <!-- the con-rod's small end on the piston pin closes the loop -->
  <sidcar:loop name="small_end" type="spherical" link1="rod" link2="piston">
    <origin xyz="0 0 0.15"/>
  </sidcar:loop>
  <sidcar:loop name="pin_axis" type="revolute" link1="engine" link2="cam">
    <origin xyz="0 0 0.3"/>
    <axis xyz="2 0 0"/>
  </sidcar:loop>
  <sidcar:gear name="timing" joint1="crank_bearing" joint2="cam_bearing"
               ratio="0.5" backlash="0.002"/>
  <sidcar:drive joint="shaker"/>
</robot>
