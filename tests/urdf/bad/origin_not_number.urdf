<!-- bad: an origin component that is not a number
     line: 7
     expect: <origin>: 'xyz': 'zero' is not a number -->
<robot name="r">
  <link name="base">
    <inertial>
      <origin xyz="0 zero 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
