<!-- bad: link 'c' is the child of two joints (urdfdom accepts this silently)
     line: 10
     expect: joint 'bc': link 'c' already has a parent joint ('ac', line 7) -->
<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="bc" type="fixed">
    <parent link="b"/>
    <child link="c"/>
  </joint>
</robot>
