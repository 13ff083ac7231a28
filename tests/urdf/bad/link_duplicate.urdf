<!-- bad: two links named 'a'
     line: 7
     expect: link 'a' is defined twice (first at line 5) -->
<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <link name="a"/>
</robot>
