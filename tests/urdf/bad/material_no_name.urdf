<!-- bad: a robot-level <material> without a name
     line: 5
     expect: <material> without a 'name' -->
<robot name="r">
  <material><color rgba="1 1 1 1"/></material>
  <link name="a"/>
</robot>
