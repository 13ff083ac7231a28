<!-- bad: a joint hanging on a reduced rotor that is not listed
     line: 14
     expect: joint 'jb' hangs on the rotor 'a' but is not in 'joints' -->
<robot name="rig" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="h"><inertial><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="ja" type="continuous">
    <parent link="h"/><child link="a"/><axis xyz="0 1 0"/>
  </joint>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="jb" type="continuous">
    <parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
  </joint>
  <sidcar:rotors housing="h" joints="ja" model="reduced"/>
</robot>
