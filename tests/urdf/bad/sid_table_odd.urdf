<!-- bad: a table with an odd count of numbers
     line: 13
     expect: 5 numbers; expected pairs -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="axle" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <sidcar:sid joint="axle" loss="0.1" omega1="1">
    <table>0 0 1 10 2</table>
  </sidcar:sid>
</robot>
