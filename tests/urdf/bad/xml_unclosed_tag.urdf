<!-- bad: a start tag that never closes (malformed XML)
     line: 7
     expect: malformed XML -->
<robot name="r">
  <link name="a">
    <visual>
  </link>
</robot>
