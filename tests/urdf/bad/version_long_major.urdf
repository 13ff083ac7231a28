<!-- bad: a version with a major number of 30 digits
     line: 4
     expect: is not of the form 'x.y' -->
<robot name="r" version="999999999999999999999999999999.0">
  <link name="a"/>
</robot>
