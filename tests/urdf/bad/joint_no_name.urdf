<!-- bad: a <joint> without a name
     line: 6
     expect: <joint> without a name -->
<robot name="r">
  <link name="a"/><link name="b"/>
  <joint type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
