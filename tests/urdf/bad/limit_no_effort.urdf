<!-- bad: <limit> without effort (urdfdom rejects it)
     line: 11
     expect: <limit>: missing attribute 'effort' -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="axle" type="revolute">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="1"/>
  </joint>
</robot>
