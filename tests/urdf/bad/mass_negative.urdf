<!-- bad: a negative mass
     line: 7
     expect: <mass>: 'value' must be >= 0 (got -2 kg) -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="-2"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
