<!-- bad: a <geometry> with two shapes
     line: 9
     expect: <geometry> has more than one shape -->
<robot name="r">
  <link name="base">
    <visual>
      <geometry>
        <box size="1 1 1"/>
        <sphere radius="1"/>
      </geometry>
    </visual>
  </link>
</robot>
