<!-- bad: a joint without <parent>
     line: 6
     expect: joint 'j': missing <parent link= -->
<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="j" type="fixed">
    <child link="b"/>
  </joint>
</robot>
