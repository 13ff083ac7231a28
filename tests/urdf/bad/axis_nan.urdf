<!-- bad: a joint axis with NaN
     line: 10
     expect: 'xyz': 'NaN' is not a number -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="axle" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 NaN 0"/>
  </joint>
</robot>
