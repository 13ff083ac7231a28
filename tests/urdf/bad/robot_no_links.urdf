<!-- bad: a robot without links
     line: 4
     expect: robot 'empty' has no <link> -->
<robot name="empty">
  <material name="m"><color rgba="1 1 1 1"/></material>
</robot>
