<!-- bad: a cylinder of radius 0
     line: 7
     expect: <cylinder>: 'radius' must be > 0 (got 0 m) -->
<robot name="r">
  <link name="base">
    <visual>
      <geometry><cylinder radius="0" length="1"/></geometry>
    </visual>
  </link>
</robot>
