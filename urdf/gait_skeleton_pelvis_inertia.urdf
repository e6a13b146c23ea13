<?xml version="1.0"?>
<!-- Gait skeleton per docs/model.md.
     World: X forward, Y lateral (stance hip -> swing hip), Z up, stance ankle at the origin.
     SI units.  12 revolute joints .
     Massless intermediate links carry no <inertial> element (zero inertia in Pinocchio).
     The pelvis is a 5 kg point mass with zero rotational inertia.
     REGULARISED VARIANT: pelvis rotational inertia 0.01*I3 (spec: 0). -->
<!-- Used by the benchmarks. It differs from urdf/gait_skeleton.urdf ONLY in the pelvis
     rotational inertia (0.01 kg m^2 about each axis here, 0 in the thesis and in
     gait_skeleton.urdf); every other mass, length, COM, inertia, joint and frame is the same
     (checked against the thesis, Appendix C, and tests/skeleton_urdf.rs). The inertia removes
     the null motion of the point-mass pelvis, so forward dynamics (ABA) runs on the full
     12-joint tree; it changes the dynamics slightly (see docs/model.md). -->
<robot name="gait_ref">
  <link name="world"/>
  <!-- stance ankle: flex (y) then add (x), at the origin -->
  <joint name="st_ankle_flex" type="revolute">
    <parent link="world"/>
    <child link="st_ankle_flex_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- massless link -->
  <link name="st_ankle_flex_link"/>
  <joint name="st_ankle_add" type="revolute">
    <parent link="st_ankle_flex_link"/>
    <child link="stance_shank"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- link 1: COM a1 = 0.5541*L1 above the ankle -->
  <link name="stance_shank">
    <inertial>
      <origin xyz="0 0 0.24070104" rpy="0 0 0"/>
      <mass value="3.16"/>
      <inertia ixx="0.0369" ixy="0" ixz="0" iyy="0.0387" iyz="0" izz="0.0063"/>
    </inertial>
  </link>
  <!-- stance knee at L1 along the shank -->
  <joint name="st_knee" type="revolute">
    <parent link="stance_shank"/>
    <child link="stance_thigh"/>
    <origin xyz="0 0 0.4344" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- link 2: COM a2 = 0.5905*L2 above the knee -->
  <link name="stance_thigh">
    <inertial>
      <origin xyz="0 0 0.2493091" rpy="0 0 0"/>
      <mass value="10.34"/>
      <inertia ixx="0.199" ixy="0" ixz="0" iyy="0.199" iyz="0" izz="0.0409"/>
    </inertial>
  </link>
  <!-- stance hip at L2: flex (y), add (x), rot (z) -->
  <joint name="st_hip_flex" type="revolute">
    <parent link="stance_thigh"/>
    <child link="st_hip_flex_link"/>
    <origin xyz="0 0 0.4222" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- massless link -->
  <link name="st_hip_flex_link"/>
  <joint name="st_hip_add" type="revolute">
    <parent link="st_hip_flex_link"/>
    <child link="st_hip_add_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- massless link -->
  <link name="st_hip_add_link"/>
  <joint name="st_hip_rot" type="revolute">
    <parent link="st_hip_add_link"/>
    <child link="pelvis"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- link 3: point mass 5 kg at (0, a3, 0), origin at the stance hip -->
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0.0855 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <!-- swing hip at (0, L3, 0): rot (z), add (x), flex (y) -->
  <joint name="sw_hip_rot" type="revolute">
    <parent link="pelvis"/>
    <child link="sw_hip_rot_link"/>
    <origin xyz="0 0.171 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- massless link -->
  <link name="sw_hip_rot_link"/>
  <joint name="sw_hip_add" type="revolute">
    <parent link="sw_hip_rot_link"/>
    <child link="sw_hip_add_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- massless link -->
  <link name="sw_hip_add_link"/>
  <joint name="sw_hip_flex" type="revolute">
    <parent link="sw_hip_add_link"/>
    <child link="swing_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- link 4: COM a4 = 0.4095*L4 below the swing hip -->
  <link name="swing_thigh">
    <inertial>
      <origin xyz="0 0 -0.1728909" rpy="0 0 0"/>
      <mass value="10.34"/>
      <inertia ixx="0.199" ixy="0" ixz="0" iyy="0.199" iyz="0" izz="0.0409"/>
    </inertial>
  </link>
  <!-- swing knee L4 below the swing hip -->
  <joint name="sw_knee" type="revolute">
    <parent link="swing_thigh"/>
    <child link="swing_shank"/>
    <origin xyz="0 0 -0.4222" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- link 5: COM a5 = 0.4459*L5 below the knee -->
  <link name="swing_shank">
    <inertial>
      <origin xyz="0 0 -0.19369896" rpy="0 0 0"/>
      <mass value="3.16"/>
      <inertia ixx="0.0369" ixy="0" ixz="0" iyy="0.0387" iyz="0" izz="0.0063"/>
    </inertial>
  </link>
  <joint name="swing_toe_fixed" type="fixed">
    <parent link="swing_shank"/>
    <child link="swing_toe"/>
    <origin xyz="0 0 -0.4344" rpy="0 0 0"/>
  </joint>
  <!-- frame: swing toe, L5 below the swing knee -->
  <link name="swing_toe"/>
  <!-- lumbar at the pelvis COM (0, a3, 0): flex (y), bend (x) -->
  <joint name="lumbar_flex" type="revolute">
    <parent link="pelvis"/>
    <child link="lumbar_flex_link"/>
    <origin xyz="0 0.0855 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- massless link -->
  <link name="lumbar_flex_link"/>
  <joint name="lumbar_bend" type="revolute">
    <parent link="lumbar_flex_link"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="100"/>
  </joint>
  <!-- link 6: COM a6 = 0.5534*L6 above the pelvis COM -->
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.29435346" rpy="0 0 0"/>
      <mass value="39.953"/>
      <inertia ixx="1.567" ixy="0" ixz="0" iyy="1.801" iyz="0" izz="0.475"/>
    </inertial>
  </link>
  <joint name="shoulder_fixed" type="fixed">
    <parent link="torso"/>
    <child link="shoulder"/>
    <origin xyz="0 0.0855 0.5319" rpy="0 0 0"/>
  </joint>
  <!-- frame: shoulder point (crutch force), (0, a3, L6) from the pelvis COM in the torso frame -->
  <link name="shoulder"/>
</robot>
