<?xml version="1.0"?>
<!-- A bob on a vertical slider with nothing to hold it: it falls for ever
     (the settle's damping only bounds its speed), so no static equilibrium
     exists (tests/sim/run_cli.sh). -->
<robot name="free_fall">
  <link name="world"/>
  <link name="bob">
    <inertial><mass value="1"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="rail" type="prismatic">
    <parent link="world"/><child link="bob"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
    <limit lower="-1e9" upper="1e9" effort="0" velocity="0"/>
  </joint>
</robot>
