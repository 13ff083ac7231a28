<!-- bad: mass '1.0 ' with a trailing blank (urdfdom rejects it)
     line: 7
     expect: urdfdom takes no blanks after it -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1.0 "/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>
