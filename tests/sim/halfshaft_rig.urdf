<?xml version="1.0"?>
<!-- A side gear (0.02 kg m^2) in a fixed housing, a half-shaft (5000 N m/rad,
     loss 0.3) to a wheel (1 kg m^2) on a hub to the world, a 1200 N m brake
     on the hub and one (brake_x) on the side gear. Used by run_cli.sh with
     halfshaft_brake.yaml. -->
<robot name="halfshaft_rig">
  <link name="world"/>
  <joint name="diff_l" type="continuous">
    <parent link="world"/><child link="side_gear_l"/><axis xyz="0 1 0"/>
  </joint>
  <link name="side_gear_l">
    <inertial><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="hub_fl" type="continuous">
    <parent link="world"/><child link="wheel_fl"/><origin xyz="0 0.7 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_fl">
    <inertial><mass value="15"/>
      <inertia ixx="0.6" ixy="0" ixz="0" iyy="1.0" iyz="0" izz="0.6"/>
    </inertial>
  </link>
  <sidcar:shaft name="halfshaft_l" link1="side_gear_l" point1="0 0.05 0"
                link2="wheel_fl" point2="0 -0.05 0" k="5000" loss="0.3"
                omega1="20"/>
  <sidcar:brake name="brake_fl" joint="hub_fl" torque_max="1200"/>
  <sidcar:brake name="brake_x" joint="diff_l" torque_max="1200"/>
</robot>
