<!-- bad: an inertia component 'abc'
     line: 8
     expect: 'ixy': 'abc' is not a number -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="abc" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
