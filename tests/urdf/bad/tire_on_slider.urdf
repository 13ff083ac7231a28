<!-- bad: a tire on a prismatic joint
     line: 14
     expect: it must be revolute or continuous -->
<robot name="rig" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="world"/>
  <link name="c"><inertial><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="lift" type="prismatic">
    <parent link="world"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="0" velocity="0"/>
  </joint>
  <link name="w"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="hub" type="continuous">
    <parent link="c"/><child link="w"/><axis xyz="0 1 0"/>
  </joint>
  <sidcar:tire name="t" joint="lift" radius="0.3"/>
</robot>
