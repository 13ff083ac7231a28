<!-- bad: an rpy with 2 numbers
     line: 7
     expect: 'rpy': expected 3 numbers, got 2 -->
<robot name="r">
  <link name="base">
    <visual>
      <origin rpy="0 1.57"/>
      <geometry><box size="1 1 1"/></geometry>
    </visual>
  </link>
</robot>
