<!-- bad: a link named 'world' that has a parent
     line: 6
     expect: only the root link may have it -->
<robot name="r">
  <link name="base"/>
  <link name="world"/>
  <joint name="j" type="fixed">
    <parent link="base"/><child link="world"/>
  </joint>
</robot>
