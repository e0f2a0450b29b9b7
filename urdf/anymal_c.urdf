<?xml version="1.0" encoding="utf-8"?>
<!--
  ANYmal C, floating base + 12 revolute joints (legged_nmpc's own description).

  Physical parameters (masses, centres of mass, inertias, joint placements, axes and limits,
  foot frames, collision primitives) come from ANYbotics' anymal_c_simple_description
  (Copyright 2020 ANYbotics, BSD-3-Clause; see urdf/LICENSE.anymal_c):
  every fixed link of that description (shells, battery, cameras, lidar, drives,
  hip_fixed/thigh_fixed/shank_fixed, FOOT inertia) is lumped into its movable parent.
  The numbers below are copied from the output of
      /usr/bin/python3 scripts/tools/lump_reference_urdf.py
  (17 significant digits, so this model reproduces the reference to rounding); this file is
  maintained by hand from that output. urdf/anymal_c.xml is the MuJoCo twin with the same
  numbers; test/robot/robot_files_test.cpp checks both against each other and the reference.

  Frames: every movable link frame is where the reference puts it (e.g. LF_HIP is rotated by
  150 deg about x relative to the base at q = 0, as in the reference). Inertials are about the
  link CoM with rpy = 0, i.e. expressed in the link frame.

  Feet: <leg>_FOOT is a massless frame fixed to the shank at the reference's FOOT frame. The
  foot collision sphere (r = 0.03 m) is centred 0.0225 m along the FOOT frame's +z axis (towards
  the knee), i.e. the FOOT frame lies inside the sphere, 0.0075 m above its lowest point when the
  FOOT z axis is vertical. The FOOT link carries only that sphere (the reference's foot adapter
  rod is moved to the shank), so a contact on a FOOT link is always a foot-sphere contact.

  Visuals and collisions are primitives only (the reference's collision primitives; no meshes).
  Total mass 52.13485 kg = sum over all links of the reference.
-->
<robot name="anymal_c">
  <material name="anymal_red"><color rgba="0.78 0.12 0.10 1"/></material>
  <material name="anymal_black"><color rgba="0.12 0.12 0.13 1"/></material>
  <material name="anymal_grey"><color rgba="0.55 0.56 0.58 1"/></material>

  <!-- Base: base + all base accessories and the 4 HAA drives (fixed to the base). -->
  <link name="base">
    <inertial>
      <origin xyz="-0.017793943143734711 -0.00017816961328741683 0.0085043390156462114" rpy="0 0 0"/>
      <mass value="26.373170000000005"/>
      <inertia ixx="0.21671174330797915" ixy="0.0092238113073508377" ixz="0.058933188704784735"
               iyy="1.7851616886173065" iyz="-0.00016377801729266432" izz="1.8336994495846779"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.58 0.14 0.18"/></geometry>
      <material name="anymal_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.58 0.14 0.18"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.2175 0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="anymal_red"/>
    </visual>
    <collision>
      <origin xyz="0.2175 0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.2175 0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="anymal_red"/>
    </visual>
    <collision>
      <origin xyz="-0.2175 0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.2175 -0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="anymal_red"/>
    </visual>
    <collision>
      <origin xyz="0.2175 -0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.2175 -0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
      <material name="anymal_red"/>
    </visual>
    <collision>
      <origin xyz="-0.2175 -0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.4695 0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.4695 0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.4695 -0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.4695 -0.07 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.4695 0 0" rpy="0 0 -3.1415926536"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="-0.4695 0 0" rpy="0 0 -3.1415926536"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.4695 -0.07 0" rpy="0 1.5707963268 -3.1415926536"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="-0.4695 -0.07 0" rpy="0 1.5707963268 -3.1415926536"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.4695 0.07 0" rpy="0 1.5707963268 -3.1415926536"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="-0.4695 0.07 0" rpy="0 1.5707963268 -3.1415926536"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.2488 0.00835 0.05128" rpy="0 0 1.5707963268"/>
      <geometry><box size="0.024 0.024 0.01"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.2488 0.00835 0.05128" rpy="0 0 1.5707963268"/>
      <geometry><box size="0.024 0.024 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.364 0 0.1335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="-0.364 0 0.1335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
    </collision>
  </link>

  <!-- ===================== LF leg ===================== -->
  <joint name="LF_HAA" type="revolute">
    <parent link="base"/>
    <child link="LF_HIP"/>
    <origin xyz="0.2999 0.104 0"
            rpy="2.6179938779900001 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- LF_HIP: LF_HIP (reference drive output) + LF_hip_fixed + the HFE drive -->
  <link name="LF_HIP">
    <inertial>
      <origin xyz="0.056660625673991612 -0.015293968803304027 -0.0082978431652548593" rpy="0 0 0"/>
      <mass value="2.7810000000000001"/>
      <inertia ixx="0.0032955264297111764" ixy="-1.0388233058723678e-05" ixz="0.00010706223273428107"
               iyy="0.005044349287688427" iyz="-0.00031949181072328558" izz="0.0057269038510383129"/>
    </inertial>
    <visual>
      <origin xyz="0.0599 -0.0119598108 -0.006905" rpy="-3.1415926536 -1.0471975512 -1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0599 -0.0119598108 -0.006905" rpy="-3.1415926536 -1.0471975512 -1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_HIP"/>
    <child link="LF_THIGH"/>
    <origin xyz="0.059900000000000002 -0.07258158909111119 -0.041905000000108453"
            rpy="-3.141592653586966 0.52359877559979318 -1.5707963267892426"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- LF_THIGH: LF_THIGH (reference drive output) + LF_thigh_fixed + the KFE drive -->
  <link name="LF_THIGH">
    <inertial>
      <origin xyz="0.030814718332790626 4.6499511915559621e-05 -0.24569573428850536" rpy="0 0 0"/>
      <mass value="3.0709999999999997"/>
      <inertia ixx="0.02956379351398896" ixy="4.4291901775859802e-05" ixz="0.0041424259528102091"
               iyy="0.029904049332850527" iyz="9.4479961187896665e-05" izz="0.0048610845306011462"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_THIGH"/>
    <child link="LF_SHANK"/>
    <origin xyz="0.1003 4.9112786267271881e-13 -0.28499999999999998"
            rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- LF_SHANK: LF_SHANK (reference drive output) + LF_shank_fixed + the FOOT inertia -->
  <link name="LF_SHANK">
    <inertial>
      <origin xyz="0.0054619992525347287 -0.061252769450365833 -0.080659781108731857" rpy="0 0 0"/>
      <mass value="0.58841999999999994"/>
      <inertia ixx="0.010161141436439234" ixy="-5.3571329219367316e-05" ixz="-2.2660426829587655e-05"
               iyy="0.0088103798213393595" iyz="-0.0018193536948128159" izz="0.0015497840809709832"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 -0.057499 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 -0.057499 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01305 -0.08795 -0.168985" rpy="0 0 -1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.01305 -0.08795 -0.168985" rpy="0 0 -1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="LF_SHANK_LF_FOOT" type="fixed">
    <parent link="LF_SHANK"/>
    <child link="LF_FOOT"/>
    <origin xyz="0.013050000000430656 -0.087949999999936093 -0.33796999999999999" rpy="0 0 -1.57079632679"/>
  </joint>
  <!-- Contact frame; no inertial (its mass is in LF_SHANK). -->
  <link name="LF_FOOT">
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>

  <!-- ===================== RF leg ===================== -->
  <joint name="RF_HAA" type="revolute">
    <parent link="base"/>
    <child link="RF_HIP"/>
    <origin xyz="0.2999 -0.104 0"
            rpy="-2.6179938779900001 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.49" upper="0.72" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- RF_HIP: RF_HIP (reference drive output) + RF_hip_fixed + the HFE drive -->
  <link name="RF_HIP">
    <inertial>
      <origin xyz="0.056763322545620533 0.015293968803303592 -0.0082978431652546061" rpy="0 0 0"/>
      <mass value="2.7810000000000001"/>
      <inertia ixx="0.0032955264297120533" ixy="-1.1005261351951884e-05" ixz="-0.00010912110284223191"
               iyy="0.0050461702880769017" iyz="0.00031949181072414996" izz="0.0057287248514255457"/>
    </inertial>
    <visual>
      <origin xyz="0.0599 0.0119598108 -0.006905" rpy="3.1415926536 -1.0471975512 1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0599 0.0119598108 -0.006905" rpy="3.1415926536 -1.0471975512 1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_HIP"/>
    <child link="RF_THIGH"/>
    <origin xyz="0.059900000000000002 0.07258158909111119 -0.041905000000108453"
            rpy="3.141592653586966 0.52359877559979318 1.5707963267892426"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- RF_THIGH: RF_THIGH (reference drive output) + RF_thigh_fixed + the KFE drive -->
  <link name="RF_THIGH">
    <inertial>
      <origin xyz="0.030814718332790626 4.6499511203945423e-05 -0.24569573428850536" rpy="0 0 0"/>
      <mass value="3.0709999999999997"/>
      <inertia ixx="0.029563793513988884" ixy="4.4395901779985196e-05" ixz="0.0041424259528102091"
               iyy="0.029904049332850527" iyz="0.0001147939610993062" izz="0.004861084530601069"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_THIGH"/>
    <child link="RF_SHANK"/>
    <origin xyz="0.1003 -4.9112786267271881e-13 -0.28499999999999998"
            rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- RF_SHANK: RF_SHANK (reference drive output) + RF_shank_fixed + the FOOT inertia -->
  <link name="RF_SHANK">
    <inertial>
      <origin xyz="0.0054619992525347287 0.061252769450365833 -0.080659781108731857" rpy="0 0 0"/>
      <mass value="0.58841999999999994"/>
      <inertia ixx="0.010161141436439234" ixy="5.3571329219367316e-05" ixz="-2.2660426829587655e-05"
               iyy="0.0088103798213393595" iyz="0.0018193536948128159" izz="0.0015497840809709832"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0.057499 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 0.057499 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01305 0.08795 -0.168985" rpy="0 0 1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.01305 0.08795 -0.168985" rpy="0 0 1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="RF_SHANK_RF_FOOT" type="fixed">
    <parent link="RF_SHANK"/>
    <child link="RF_FOOT"/>
    <origin xyz="0.013050000000430656 0.087949999999936093 -0.33796999999999999" rpy="0 0 1.57079632679"/>
  </joint>
  <!-- Contact frame; no inertial (its mass is in RF_SHANK). -->
  <link name="RF_FOOT">
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>

  <!-- ===================== LH leg ===================== -->
  <joint name="LH_HAA" type="revolute">
    <parent link="base"/>
    <child link="LH_HIP"/>
    <origin xyz="-0.2999 0.104 0"
            rpy="-2.6179938779900001 0 3.1415926535895866"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- LH_HIP: LH_HIP (reference drive output) + LH_hip_fixed + the HFE drive -->
  <link name="LH_HIP">
    <inertial>
      <origin xyz="0.056763322546076259 0.015293968803292287 -0.0082978431652548593" rpy="0 0 0"/>
      <mass value="2.7810000000000001"/>
      <inertia ixx="0.0032955264297111712" ixy="-1.1005261347922067e-05" ixz="-0.00010912110284194381"
               iyy="0.005046170288084806" iyz="0.00031949181072330802" izz="0.0057287248514346859"/>
    </inertial>
    <visual>
      <origin xyz="0.0599 0.0119598108 -0.006905" rpy="-3.1415926536 -1.0471975512 1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0599 0.0119598108 -0.006905" rpy="-3.1415926536 -1.0471975512 1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_HIP"/>
    <child link="LH_THIGH"/>
    <origin xyz="0.059900000000015011 0.072581589091098797 -0.041905000000108453"
            rpy="-3.141592653586966 0.52359877559979318 1.570796326800344"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- LH_THIGH: LH_THIGH (reference drive output) + LH_thigh_fixed + the KFE drive -->
  <link name="LH_THIGH">
    <inertial>
      <origin xyz="0.030814718332790626 4.6499511915559621e-05 -0.24569573428850536" rpy="0 0 0"/>
      <mass value="3.0709999999999997"/>
      <inertia ixx="0.02956379351398896" ixy="4.4395901775859807e-05" ixz="0.0041424259528101085"
               iyy="0.029904049332850527" iyz="0.00011479396118789666" izz="0.0048610845306011462"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_THIGH"/>
    <child link="LH_SHANK"/>
    <origin xyz="0.1003 4.9112786267271881e-13 -0.28499999999999998"
            rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- LH_SHANK: LH_SHANK (reference drive output) + LH_shank_fixed + the FOOT inertia -->
  <link name="LH_SHANK">
    <inertial>
      <origin xyz="0.0054619992519348692 0.061252769450419325 -0.080659781108731857" rpy="0 0 0"/>
      <mass value="0.58841999999999994"/>
      <inertia ixx="0.010161141436438184" ixy="5.3571329232595572e-05" ixz="-2.2660426847404905e-05"
               iyy="0.0088103798213404107" iyz="0.0018193536948125943" izz="0.0015497840809709836"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0.057499 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 0.057499 0" rpy="1.5707963268 0 -1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01305 0.08795 -0.168985" rpy="0 0 -1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.01305 0.08795 -0.168985" rpy="0 0 -1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="LH_SHANK_LH_FOOT" type="fixed">
    <parent link="LH_SHANK"/>
    <child link="LH_FOOT"/>
    <origin xyz="0.013049999999569345 0.087950000000063908 -0.33796999999999999" rpy="0 0 -1.57079632679"/>
  </joint>
  <!-- Contact frame; no inertial (its mass is in LH_SHANK). -->
  <link name="LH_FOOT">
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>

  <!-- ===================== RH leg ===================== -->
  <joint name="RH_HAA" type="revolute">
    <parent link="base"/>
    <child link="RH_HIP"/>
    <origin xyz="-0.2999 -0.104 0"
            rpy="2.6179938779900001 0 3.1415926535895866"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.49" upper="0.72" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- RH_HIP: RH_HIP (reference drive output) + RH_hip_fixed + the HFE drive -->
  <link name="RH_HIP">
    <inertial>
      <origin xyz="0.05666062567444103 -0.015293968803315313 -0.0082978431652546061" rpy="0 0 0"/>
      <mass value="2.7810000000000001"/>
      <inertia ixx="0.0032955264297120489" ixy="-1.0388233062037313e-05" ixz="0.00010706223273443262"
               iyy="0.005044349287696581" iyz="-0.00031949181072417218" izz="0.0057269038510452223"/>
    </inertial>
    <visual>
      <origin xyz="0.0599 -0.0119598108 -0.006905" rpy="3.1415926536 -1.0471975512 -1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0599 -0.0119598108 -0.006905" rpy="3.1415926536 -1.0471975512 -1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_HIP"/>
    <child link="RH_THIGH"/>
    <origin xyz="0.059899999999984993 -0.072581589091123583 -0.041905000000108453"
            rpy="3.141592653586966 0.52359877559979318 -1.5707963268007574"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- RH_THIGH: RH_THIGH (reference drive output) + RH_thigh_fixed + the KFE drive -->
  <link name="RH_THIGH">
    <inertial>
      <origin xyz="0.030814718332790626 4.6499511203945423e-05 -0.24569573428850536" rpy="0 0 0"/>
      <mass value="3.0709999999999997"/>
      <inertia ixx="0.029563793513988884" ixy="4.4291901779985192e-05" ixz="0.0041424259528101085"
               iyy="0.029904049332850527" iyz="9.4479961099306207e-05" izz="0.004861084530601069"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.5707963268"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_THIGH"/>
    <child link="RH_SHANK"/>
    <origin xyz="0.1003 -4.9112786267271881e-13 -0.28499999999999998"
            rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.42477796077" upper="9.42477796077" effort="80.0" velocity="7.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- RH_SHANK: RH_SHANK (reference drive output) + RH_shank_fixed + the FOOT inertia -->
  <link name="RH_SHANK">
    <inertial>
      <origin xyz="0.0054619992519348692 -0.061252769450419325 -0.080659781108731857" rpy="0 0 0"/>
      <mass value="0.58841999999999994"/>
      <inertia ixx="0.010161141436438184" ixy="-5.3571329232595572e-05" ixz="-2.2660426847404905e-05"
               iyy="0.0088103798213404107" iyz="-0.0018193536948125943" izz="0.0015497840809709836"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 -0.057499 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.02 -0.057499 0" rpy="1.5707963268 0 1.5707963268"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01305 -0.08795 -0.168985" rpy="0 0 1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
      <material name="anymal_grey"/>
    </visual>
    <collision>
      <origin xyz="0.01305 -0.08795 -0.168985" rpy="0 0 1.5707963268"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
  </link>
  <joint name="RH_SHANK_RH_FOOT" type="fixed">
    <parent link="RH_SHANK"/>
    <child link="RH_FOOT"/>
    <origin xyz="0.013049999999569345 -0.087950000000063908 -0.33796999999999999" rpy="0 0 1.57079632679"/>
  </joint>
  <!-- Contact frame; no inertial (its mass is in RH_SHANK). -->
  <link name="RH_FOOT">
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="anymal_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
