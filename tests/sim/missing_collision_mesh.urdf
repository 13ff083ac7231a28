<?xml version="1.0"?>
<!-- Valid URDF that cannot be simulated: the collision mesh is not there.
     `check` warns; `run` refuses it with exit 2. -->
<robot name="missing_collision_mesh">
  <link name="world"/>
  <link name="arm">
    <inertial>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <collision>
      <geometry><mesh filename="meshes/not_here.stl"/></geometry>
    </collision>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="world"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
