<!-- bad: a colour component above 1
     line: 6
     expect: component 3 (255) is outside [0, 1] -->
<robot name="r">
  <material name="m">
    <color rgba="1 0.5 255 1"/>
  </material>
  <link name="a"/>
</robot>
