<!-- bad: a version whose minor number has 70 digits (fuzzer: overflowed)
     line: 4
     expect: is not of the form 'x.y' -->
<robot name="r" version="1.111111111111111111111111111111111111111111111111111111111111111111110">
  <link name="a"/>
</robot>
