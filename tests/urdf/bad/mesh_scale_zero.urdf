<!-- bad: a mesh scaled by 0 along y
     line: 7
     expect: 'scale' must not be 0 -->
<robot name="r">
  <link name="base">
    <visual>
      <geometry><mesh filename="a.stl" scale="1 0 1"/></geometry>
    </visual>
  </link>
</robot>
