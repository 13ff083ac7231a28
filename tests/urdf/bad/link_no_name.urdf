<!-- bad: a <link> without a name
     line: 6
     expect: <link> without a name -->
<robot name="r">
  <link name="a"/>
  <link/>
</robot>
