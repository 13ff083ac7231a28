<!-- bad: principal moments 1, 1, 3 violate ixx + iyy >= izz
     line: 8
     expect: violates the triangle inequality -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/>
    </inertial>
  </link>
</robot>
