<!-- bad: version '1' is not of the form x.y
     line: 4
     expect: is not of the form 'x.y' -->
<robot name="r" version="1">
  <link name="a"/>
</robot>
