<?xml version="1.0"?>
<!-- A plain URDF, no sidcar elements: a pendulum on a hinge about y whose
     origin tilts it by 0.3 rad (tests/sim/run_cli.sh: the joint, body
     position and orientation channels any URDF gets). -->
<robot name="pendulum">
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
