<!-- bad: a joint whose child link does not exist
     line: 8
     expect: joint 'j': unknown child link 'ghost' -->
<robot name="r">
  <link name="a"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="ghost"/>
  </joint>
</robot>
