<!-- bad: sidcar:sid with loss < 0 (the DESIGN.md example)
     line: 12
     expect: joint 'mount_fl': sidcar:sid: 'loss' must be >= 0 -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="mount_fl" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <sidcar:sid joint="mount_fl" k="1e4" loss="-0.3" omega1="2"/>
</robot>
