<!-- bad: a table whose x goes back
     line: 13
     expect: x must increase strictly: point 4 has x = 1 after x = 2 -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="axle" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <sidcar:sid joint="axle" loss="0.1" omega1="1">
    <table>-1 -10  0 0  2 20  1 10</table>
  </sidcar:sid>
</robot>
