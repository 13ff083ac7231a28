<!-- bad: scheme tracking with omega1 0 (it needs the lowest frequency it tracks)
     line: 12
     expect: scheme tracking needs 'omega1' > 0 -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="axle" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <sidcar:sid joint="axle" k="1000" loss="0.2" omega1="0" scheme="tracking"/>
</robot>
