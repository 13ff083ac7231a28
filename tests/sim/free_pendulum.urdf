<?xml version="1.0"?>
<!-- A pendulum with nothing that damps it: it swings for ever, so the
     static equilibrium is not found (tests/sim/run_cli.sh). -->
<robot name="free_pendulum">
  <link name="world"/>
  <link name="bob">
    <inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="pivot" type="continuous">
    <parent link="world"/><child link="bob"/>
    <origin xyz="0 0 1" rpy="0 0.3 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
