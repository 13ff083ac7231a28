<!-- bad: ladder_states_fraction
     line: 12
     expect: 'states' must be a whole number 1..16 -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="axle" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <sidcar:sid joint="axle" k="1000" loss="0.2" omega1="1" omega2="100" scheme="ladder" states="2.5"/>
</robot>
