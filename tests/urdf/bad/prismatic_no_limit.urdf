<!-- bad: a prismatic joint without <limit>
     line: 7
     expect: a prismatic joint needs <limit -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="axle" type="prismatic">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
