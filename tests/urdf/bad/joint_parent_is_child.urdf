<!-- bad: a joint whose parent is its child
     line: 7
     expect: joint 'j': the parent and the child are the same link 'b' -->
<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j" type="fixed">
    <parent link="b"/><child link="b"/>
  </joint>
</robot>
