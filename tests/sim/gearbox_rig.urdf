<?xml version="1.0"?>
<!-- Two gears of a gearbox on the world: a light input shaft and a heavy
     output shaft 0.1 m apart, 1st gear -0.3 and 2nd gear -0.6, engaged by
     the run's input `gear` (tests/sim/run_cli.sh, gearbox_shift.yaml). -->
<robot name="gearbox_rig">
  <link name="world"/>
  <joint name="input" type="continuous">
    <parent link="world"/>
    <child link="in"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="in">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="output" type="continuous">
    <parent link="world"/>
    <child link="out"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="out">
    <inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <sidcar:gear name="first" joint1="input" joint2="output" ratio="-0.3" select="1"/>
  <sidcar:gear name="second" joint1="input" joint2="output" ratio="-0.6" select="2"/>
</robot>
