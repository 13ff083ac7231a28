<!-- bad: mass NaN
     line: 7
     expect: link 'base': <mass>: 'value': 'nan' is not a number -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="nan"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
