<?xml version="1.0"?>
<!-- Fixed-joint merging and zero-pose kinematics, with numbers a test can
     check by hand (tests/urdf/model_load_test.c):
     - 'base' (2 kg, COM at x = 0.1) and 'payload' (1 kg) fixed to it with a
       90 degree yaw: one body of 3 kg, inertia by the parallel-axis theorem;
     - 'arm' on a revolute joint, 'hand' fixed to the arm: a second body;
     - a visual mesh by relative path and a collision mesh by package://. -->
<robot name="merge_test" version="1.0" xmlns:sidcar="https://sidcar.dev/urdf">
  <material name="steel">
    <color rgba="0.6 0.6 0.65 1"/>
  </material>
  <link name="base">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>
    </inertial>
    <visual>
      <geometry><box size="0.4 0.2 0.1"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <geometry><box size="0.4 0.2 0.1"/></geometry>
    </collision>
  </link>
  <link name="payload">
    <inertial>
      <origin xyz="0 0.5 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin xyz="0 0.5 0"/>
      <geometry><mesh filename="meshes/plate.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="package://sidcar_test_parts/meshes/bracket.stl"/></geometry>
    </collision>
  </link>
  <joint name="payload_mount" type="fixed">
    <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/>
    <parent link="base"/>
    <child link="payload"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 0.25"/>
      <mass value="0.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
      <material name="red"/>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.05" rpy="0 1.5707963267948966 0"/>
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 2 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="hand">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
    </visual>
  </link>
  <joint name="wrist" type="fixed">
    <origin xyz="0 0 0.5"/>
    <parent link="arm"/>
    <child link="hand"/>
  </joint>
  <!-- a bushing from the world (the root is not named 'world') to the
       hand, at the hand's origin: frame2 is there, turned back by the
       shoulder's 90 degree pitch -->
  <sidcar:bushing name="hand_mount" link1="world" link2="hand">
    <origin xyz="0.5 0 0.05"/>
    <channel axis="x y z" k="1e5" loss="0.2" omega1="1"/>
    <channel axis="rx ry rz" k="500" loss="0.1" omega1="1" omega2="0.5"/>
  </sidcar:bushing>
</robot>
