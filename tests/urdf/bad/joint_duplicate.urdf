<!-- bad: two joints named 'j'
     line: 7
     expect: joint 'j' is defined twice (first at line 6) -->
<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j" type="fixed"><parent link="a"/><child link="c"/></joint>
</robot>
