<!-- bad: a joint without a type
     line: 6
     expect: joint 'j': missing attribute 'type' -->
<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="j"><parent link="a"/><child link="b"/></joint>
</robot>
