<!-- bad: numbers separated by a tab (urdfdom splits at spaces only)
     line: 7
     expect: separate numbers with spaces -->
<robot name="r">
  <link name="base">
    <visual>
      <origin xyz="0	0 1"/>
      <geometry><box size="1 1 1"/></geometry>
    </visual>
  </link>
</robot>
