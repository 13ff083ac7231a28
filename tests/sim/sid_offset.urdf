<?xml version="1.0"?>
<!-- A 1 kg mass hanging on a SID spring (k = 1e4 N/m) on a vertical slider:
     tests/sim/offset_cli.sh moves the spring's zero position with the
     scenario input offset.column (tests/sim/sid_offset.yaml). -->
<robot name="sid_offset">
  <link name="world"/>
  <link name="mass">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="world"/><child link="mass"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="0"/>
    <dynamics damping="20"/>
  </joint>
  <sidcar:sid joint="lift" name="column" k="1e4" loss="0.05" omega1="2"/>
  <sidcar:damper name="shock" joint="lift" c="5"/>
</robot>
