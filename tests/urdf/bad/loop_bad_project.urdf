<!-- bad: a loop whose project is not true or false
     line: 23
     expect: 'project': 'yes' is not one of false, true -->
<robot name="rig" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="world"/>
  <link name="engine"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="engine_free" type="floating">
    <parent link="world"/><child link="engine"/>
  </joint>
  <link name="crank"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="crank_bearing" type="continuous">
    <parent link="engine"/><child link="crank"/><axis xyz="1 0 0"/>
  </joint>
  <link name="piston"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="bore" type="prismatic">
    <parent link="engine"/><child link="piston"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <link name="bracket"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="bracket_fix" type="fixed">
    <parent link="engine"/><child link="bracket"/>
  </joint>
  <sidcar:loop name="pin" type="spherical" link1="crank" link2="piston" project="yes"/>
</robot>
