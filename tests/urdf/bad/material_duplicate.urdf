<!-- bad: material 'white' defined twice (urdfdom rejects it)
     line: 7
     expect: material 'white' is defined twice (first at line 5); urdfdom rejects -->
<robot name="r">
  <material name="white"><color rgba="1 1 1 1"/></material>
  <link name="a"/>
  <material name="white"><color rgba="0.9 0.9 0.9 1"/></material>
</robot>
