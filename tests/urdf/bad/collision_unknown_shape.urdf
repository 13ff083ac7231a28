<!-- bad: a collision of an unknown shape
     line: 7
     expect: <collision>: unknown geometry <capsule> -->
<robot name="r">
  <link name="base">
    <collision>
      <geometry><capsule radius="1" length="2"/></geometry>
    </collision>
  </link>
</robot>
