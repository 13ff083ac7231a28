<!-- bad: an unexpanded xacro $(find ...) in a mesh filename
     line: 7
     expect: unexpanded xacro expression '$(find my_pkg) -->
<robot name="r">
  <link name="base">
    <visual><geometry>
      <mesh filename="$(find my_pkg)/meshes/a.stl"/>
    </geometry></visual>
  </link>
</robot>
