<?xml version="1.0"?>
<!-- A 1 kg body on a soft bushing (stable at dt = 1e-3 s: a bushing too
     stiff for the step is refused when the run is built). The test drives
     it with an external torque far beyond what the bushing holds
     (run options torque-link mass, torque-mean 1e4): the run must diverge and stop
     with a message naming the time and the body, rows kept. -->
<robot name="diverge">
  <link name="world"/>
  <link name="mass">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="free" type="floating">
    <parent link="world"/>
    <child link="mass"/>
    <origin xyz="0 0 1"/>
  </joint>
  <sidcar:bushing name="too_stiff" link1="world" link2="mass">
    <origin xyz="0 0 1"/>
    <channel axis="x y z" k="1e5" loss="0.1" omega1="2"/>
    <channel axis="rx ry rz" k="10" loss="0.1" omega1="2"/>
  </sidcar:bushing>
</robot>
