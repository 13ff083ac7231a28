<!-- bad: a box with a negative size
     line: 7
     expect: <box>: 'size' must be > 0 in every direction -->
<robot name="r">
  <link name="base">
    <collision>
      <geometry><box size="1 -0.5 1"/></geometry>
    </collision>
  </link>
</robot>
