<!-- bad: a reduced engine whose piston is pinned to no con-rod
     line: 15
     expect: no sidcar:loop (before this element) pins piston 'piston' -->
<robot name="one_cylinder" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="world"/>
  <link name="block"><inertial><mass value="50"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="block_fix" type="fixed"><parent link="world"/><child link="block"/></joint>
  <link name="crankshaft"><inertial><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="crank" type="continuous"><parent link="block"/><child link="crankshaft"/><axis xyz="0 1 0"/></joint>
  <link name="rod"><inertial><origin xyz="0 0 0.041"/><mass value="0.45"/><inertia ixx="1.8e-3" ixy="0" ixz="0" iyy="1.75e-3" iyz="0" izz="1.2e-4"/></inertial></link>
  <joint name="crank_pin" type="continuous"><parent link="crankshaft"/><child link="rod"/><origin xyz="0 0 0.0378"/><axis xyz="0 1 0"/></joint>
  <link name="piston"><inertial><mass value="0.3"/><inertia ixx="2.4e-4" ixy="0" ixz="0" iyy="2.4e-4" iyz="0" izz="2.2e-4"/></inertial></link>
  <joint name="bore" type="prismatic"><parent link="block"/><child link="piston"/><origin xyz="0 0 0.1738"/><axis xyz="0 0 1"/><limit lower="-0.1" upper="0.1" effort="1e5" velocity="50"/></joint>

  <sidcar:engine name="engine" crank="crank" pistons="bore" model="reduced"/>
</robot>
