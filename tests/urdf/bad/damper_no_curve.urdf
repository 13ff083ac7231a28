<!-- bad: a damper with neither curve nor c
     line: 12
     expect: missing attribute 'curve' (v:F points) or 'c' (linear) -->
<robot name="r" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="body"><inertial><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="carrier"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="strut" type="prismatic">
    <parent link="body"/>
    <child link="carrier"/>
    <axis xyz="0 0 1"/><limit lower="-0.1" upper="0.1" effort="0" velocity="0"/>
  </joint>
  <sidcar:damper name="shock" joint="strut"/>
</robot>
