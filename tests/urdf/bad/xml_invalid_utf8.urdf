<!-- bad: a byte that is not UTF-8 (Latin-1 e-acute)
     line: 5
     expect: is not valid UTF-8 -->
<robot name="r">
  <link name="café"/>
</robot>
