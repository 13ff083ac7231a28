<!-- bad: <robot> without a name
     line: 4
     expect: <robot> without a 'name' -->
<robot>
  <link name="a"/>
</robot>
