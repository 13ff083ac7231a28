<!-- tests/cli/state.sh: three free boxes resting on the ground by ODE
     contacts (a slope and an external torque on one: the contact joints and
     the torques due at t = 0 are part of what a saved state restores). -->
<robot name='boxes'>
 <link name='world'/>
 <link name='a'>
  <inertial><origin xyz='0 0 0.1'/><mass value='10'/>
   <inertia ixx='0.0667' ixy='0' ixz='0' iyy='0.0667' iyz='0' izz='0.0667'/></inertial>
  <collision><origin xyz='0 0 0.1'/><geometry><box size='0.2 0.2 0.2'/></geometry></collision>
 </link>
 <link name='b'>
  <inertial><origin xyz='0.5 0 0.1'/><mass value='5'/>
   <inertia ixx='0.03' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.03'/></inertial>
  <collision><origin xyz='0.5 0 0.1'/><geometry><box size='0.2 0.2 0.2'/></geometry></collision>
 </link>
 <link name='c'>
  <inertial><origin xyz='1.0 0 0.1'/><mass value='5'/>
   <inertia ixx='0.03' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.03'/></inertial>
  <collision><origin xyz='1.0 0 0.1'/><geometry><box size='0.2 0.2 0.2'/></geometry></collision>
 </link>
<joint name='ja' type='floating'><parent link='world'/><child link='a'/></joint>
<joint name='jb' type='floating'><parent link='world'/><child link='b'/></joint>
<joint name='jc' type='floating'><parent link='world'/><child link='c'/></joint>
</robot>
