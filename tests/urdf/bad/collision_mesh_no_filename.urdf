<!-- bad: a collision mesh without a filename
     line: 7
     expect: <collision>: <mesh>: missing attribute 'filename' -->
<robot name="r">
  <link name="base">
    <collision>
      <geometry><mesh scale="1 1 1"/></geometry>
    </collision>
  </link>
</robot>
