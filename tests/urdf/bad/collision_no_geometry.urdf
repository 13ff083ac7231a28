<!-- bad: a collision without <geometry>
     line: 6
     expect: <collision>: no <geometry> -->
<robot name="r">
  <link name="base">
    <collision>
      <origin xyz="0 0 0"/>
    </collision>
  </link>
</robot>
