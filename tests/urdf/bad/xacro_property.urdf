<!-- bad: an unexpanded xacro ${...} property in a length
     line: 7
     expect: unexpanded xacro expression '${wheel_radius}' -->
<robot name="r">
  <link name="base">
    <visual><geometry>
      <cylinder radius="${wheel_radius}" length="0.1"/>
    </geometry></visual>
  </link>
</robot>
