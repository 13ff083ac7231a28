<!-- bad: two links without a parent
     line: 6
     expect: links 'a' (line 5) and 'c' both have no parent joint -->
<robot name="r">
  <link name="a"/><link name="b"/>
  <link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
