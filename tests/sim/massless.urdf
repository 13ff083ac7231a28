<?xml version="1.0"?>
<!-- Valid URDF that cannot be simulated: the link on the moving joint has
     no mass. `check` warns; `run` refuses it with exit 2. -->
<robot name="massless">
  <link name="world"/>
  <link name="arm"/>
  <joint name="hinge" type="continuous">
    <parent link="world"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
