<!-- bad: a xacro:include element: a xacro file, not URDF
     line: 5
     expect: this is a xacro file -->
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="wheel.xacro"/>
  <link name="a"/>
</robot>
