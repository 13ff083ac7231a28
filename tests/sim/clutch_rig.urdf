<?xml version="1.0"?>
<!-- A flywheel (0.2 kg m^2) and a clutch disc (0.05 kg m^2) on a common
     axis, a 50 N m clutch between them (2 x 0.4 x 625 N x 0.1 m). Used by
     run_cli.sh with clutch_engage.yaml. -->
<robot name="clutch_rig">
  <link name="world"/>
  <joint name="crank" type="continuous">
    <parent link="world"/><child link="flywheel"/><axis xyz="0 0 1"/>
  </joint>
  <link name="flywheel">
    <inertial><mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <joint name="input" type="continuous">
    <parent link="world"/><child link="disc"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="disc">
    <inertial><mass value="2"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <sidcar:clutch name="clutch" joint1="crank" joint2="input" mu="0.4"
                 clamp_force="625" radius="0.1" surfaces="2"/>
</robot>
