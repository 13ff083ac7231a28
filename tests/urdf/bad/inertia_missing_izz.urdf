<!-- bad: <inertia> without izz
     line: 8
     expect: <inertia>: missing attribute 'izz' -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0"/>
    </inertial>
  </link>
</robot>
