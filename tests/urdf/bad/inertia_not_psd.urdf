<!-- bad: an inertia with a negative principal moment
     line: 8
     expect: <inertia> is not positive semidefinite -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
