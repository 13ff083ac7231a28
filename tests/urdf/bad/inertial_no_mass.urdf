<!-- bad: <inertial> without <mass>
     line: 6
     expect: link 'base': <inertial> has no <mass> -->
<robot name="r">
  <link name="base">
    <inertial>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
