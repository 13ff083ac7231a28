<!-- bad: <inertial> without <inertia>
     line: 6
     expect: link 'base': <inertial> has no <inertia> -->
<robot name="r">
  <link name="base">
    <inertial>
      <mass value="1"/>
    </inertial>
  </link>
</robot>
