<!-- bad: a mesh scale with 4 numbers
     line: 7
     expect: 'scale': expected 3 numbers, got 4 -->
<robot name="r">
  <link name="base">
    <visual>
      <geometry><mesh filename="a.stl" scale="1 1 1 1"/></geometry>
    </visual>
  </link>
</robot>
