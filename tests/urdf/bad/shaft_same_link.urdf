<!-- bad: a half-shaft with both ends on one link
     line: 14
     expect: 'link1' and 'link2' are the same link -->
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
  <sidcar:shaft name="hs" link1="w" point1="0 0 0" link2="w" point2="0 0.1 0" k="5000" loss="0.2" omega1="2"/>
</robot>
