<!-- bad: a half-shaft whose joint centres coincide: no axis
     line: 14
     expect: 'point1' and 'point2' coincide -->
<robot name="rig" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="world"/>
  <link name="g"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="diff" type="continuous">
    <parent link="world"/><child link="g"/><axis xyz="0 1 0"/>
  </joint>
  <link name="w"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="hub" type="continuous">
    <parent link="world"/><child link="w"/><origin xyz="0 0.7 0"/><axis xyz="0 1 0"/>
  </joint>
  <sidcar:shaft name="hs" link1="g" point1="0 0.7 0" link2="w" point2="0 0 0" k="5000" loss="0.2" omega1="2"/>
</robot>
