<!-- bad: a sphere of negative radius
     line: 7
     expect: <sphere>: 'radius' must be > 0 -->
<robot name="r">
  <link name="base">
    <collision>
      <geometry><sphere radius="-0.1"/></geometry>
    </collision>
  </link>
</robot>
