<!-- bad: a crank torque of 6 cylinders
     line: 10
     expect: 'cylinders' must be 4 -->
<robot name="rig" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="world"/>
  <link name="crank"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="crank_bearing" type="continuous">
    <parent link="world"/><child link="crank"/><axis xyz="0 0 1"/>
  </joint>
  <sidcar:crank_torque name="e" joint="crank_bearing" cylinders="6" gas_order2="3" osc_mass="0.5" crank_radius="0.04"/>
</robot>
