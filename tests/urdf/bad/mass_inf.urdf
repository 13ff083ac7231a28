<!-- bad: mass that overflows to infinity
     line: 7
     expect: '1e999' is not a finite number -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1e999"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
