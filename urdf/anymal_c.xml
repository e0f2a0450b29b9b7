<!--
  ANYmal C for MuJoCo 2.2 (legged_nmpc's own model; the twin of urdf/anymal_c.urdf).

  Physical parameters from ANYbotics' anymal_c_simple_description (Copyright 2020 ANYbotics,
  BSD-3-Clause; see urdf/LICENSE.anymal_c), lumped onto the 13 movable links
  by scripts/tools/lump_reference_urdf.py. Body poses, joint axes/ranges and inertials carry the
  same 17-digit numbers as the URDF, so MuJoCo's mass matrix equals the URDF's
  (test/robot/robot_files_test.cpp checks bodies, inertias and foot positions against the URDF).
  Inertials are given as principal axes (quat + diaginertia, from the script's "mjcf" lines)
  rather than fullinertia: MuJoCo 2.2 diagonalises fullinertia with mju_eig3, which stops at
  about 1e-6 relative error; the script's eigen-decomposition reproduces the URDF's inertia
  tensors to 1e-16.

  Deliberately NOT modelled: joint armature (rotor inertia), joint damping and frictionloss are
  all zero, so the dynamics are exactly the URDF rigid-body dynamics; the whole-body controller
  supplies the damping through its torques.

  Contacts: only robot-vs-world contacts exist (robot geoms have contype 0, conaffinity 1; a
  default world geom has contype 1), so the legs never collide with each other or the base.
  Each collision geom sits in the body it moves with; the foot spheres (r = 0.03 m, geom names
  LF_FOOT ... RH_FOOT) are in the massless bodies LF_FOOT ... RH_FOOT welded to the shanks, so
  a foot contact is a contact whose body is a *_FOOT body. Robot geoms have priority 1, so their
  friction 0.8, condim 3, solref and solimp are used against any world geom.

  Frames: site <leg>_FOOT = the reference FOOT frame (inside the sphere, 0.0225 m below its
  centre along the frame's z axis); site imu = base origin.
  Visual geoms: group 1 (no contacts); collision geoms: group 3 (hidden by default).
-->
<mujoco model="anymal_c">
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <!-- 1 kHz semi-implicit Euler: stable with the stiff foot contact below (checked by the drop
       tests in test/robot/robot_files_test.cpp). "implicit" gives identical results here
       because nothing is velocity-dependent (no joint damping, plain torque motors).
       Elliptic cones: the exact Coulomb cone, as in the MPC's friction-cone constraint.
       noslip_iterations 3: MuJoCo's soft friction otherwise lets a standing foot creep
       (about 2.5 cm in 5 s under a PD stance); with it the stance feet stay put (< 1e-5 m). -->
  <option timestep="0.001" integrator="Euler" cone="elliptic" noslip_iterations="3"/>
  <size njmax="400" nconmax="100"/>

  <default>
    <default class="anymal">
      <joint type="hinge" damping="0" armature="0" frictionloss="0"/>
      <motor gear="1" ctrllimited="true" ctrlrange="-80 80"/>
      <site group="4" rgba="0.1 0.8 0.1 1" size="0.01"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="1"/>
      </default>
      <default class="collision">
        <!-- solref 0.005 s (critically damped): about 2 mm foot penetration when standing,
             against about 28 mm with MuJoCo's default 0.02 s; still well above the 2 x timestep
             MuJoCo needs for a stable contact. solimp is MuJoCo's default. -->
        <geom contype="0" conaffinity="1" group="3" priority="1" condim="3"
              friction="0.8 0.005 0.0001" solref="0.005 1" solimp="0.9 0.95 0.001"
              rgba="0.9 0.5 0.1 0.4"/>
        <default class="foot">
          <geom type="sphere" size="0.03"/>
        </default>
      </default>
    </default>
  </default>

  <asset>
    <material name="anymal_red" rgba="0.78 0.12 0.10 1"/>
    <material name="anymal_black" rgba="0.12 0.12 0.13 1"/>
    <material name="anymal_grey" rgba="0.55 0.56 0.58 1"/>
  </asset>

  <worldbody>
    <!-- Base: base + all base accessories and the 4 HAA drives of the reference. -->
    <!-- qpos0: base 0.64 m up; legs point straight down at q = 0 and the foot spheres clear the
         floor by about 1 cm. -->
    <body name="base" pos="0 0 0.64" childclass="anymal">
      <freejoint name="base_free"/>
      <inertial pos="-0.017793943143734711 -0.00017816961328741683 0.0085043390156462114" mass="26.373170000000005"
                quat="0.99982871432328613 -0.0017500943045330817 0.018194530831434172 -0.0029048635758202076"
                diaginertia="0.21451252716746358 1.7852152715540828 1.8358450827884178"/>
      <site name="imu" pos="0 0 0"/>
      <geom class="visual" type="box" size="0.29 0.07 0.09" material="anymal_red"/>
      <geom class="collision" type="box" size="0.29 0.07 0.09"/>
      <geom class="visual" type="cylinder" size="0.09 0.0725" pos="0.2175 0.07 0" quat="0.7071067812 0 0.7071067812 0" material="anymal_red"/>
      <geom class="collision" type="cylinder" size="0.09 0.0725" pos="0.2175 0.07 0" quat="0.7071067812 0 0.7071067812 0"/>
      <geom class="visual" type="cylinder" size="0.09 0.0725" pos="-0.2175 0.07 0" quat="0.7071067812 0 0.7071067812 0" material="anymal_red"/>
      <geom class="collision" type="cylinder" size="0.09 0.0725" pos="-0.2175 0.07 0" quat="0.7071067812 0 0.7071067812 0"/>
      <geom class="visual" type="cylinder" size="0.09 0.0725" pos="0.2175 -0.07 0" quat="0.7071067812 0 0.7071067812 0" material="anymal_red"/>
      <geom class="collision" type="cylinder" size="0.09 0.0725" pos="0.2175 -0.07 0" quat="0.7071067812 0 0.7071067812 0"/>
      <geom class="visual" type="cylinder" size="0.09 0.0725" pos="-0.2175 -0.07 0" quat="0.7071067812 0 0.7071067812 0" material="anymal_red"/>
      <geom class="collision" type="cylinder" size="0.09 0.0725" pos="-0.2175 -0.07 0" quat="0.7071067812 0 0.7071067812 0"/>
      <geom class="visual" type="box" size="0.055 0.07 0.09" pos="0.4695 0 0" material="anymal_black"/>
      <geom class="collision" type="box" size="0.055 0.07 0.09" pos="0.4695 0 0"/>
      <geom class="visual" type="cylinder" size="0.09 0.055" pos="0.4695 0.07 0" quat="0.7071067812 0 0.7071067812 0" material="anymal_black"/>
      <geom class="collision" type="cylinder" size="0.09 0.055" pos="0.4695 0.07 0" quat="0.7071067812 0 0.7071067812 0"/>
      <geom class="visual" type="cylinder" size="0.09 0.055" pos="0.4695 -0.07 0" quat="0.7071067812 0 0.7071067812 0" material="anymal_black"/>
      <geom class="collision" type="cylinder" size="0.09 0.055" pos="0.4695 -0.07 0" quat="0.7071067812 0 0.7071067812 0"/>
      <geom class="visual" type="box" size="0.055 0.07 0.09" pos="-0.4695 0 0" quat="0 0 0 -1" material="anymal_black"/>
      <geom class="collision" type="box" size="0.055 0.07 0.09" pos="-0.4695 0 0" quat="0 0 0 -1"/>
      <geom class="visual" type="cylinder" size="0.09 0.055" pos="-0.4695 -0.07 0" quat="0 0.7071067812 0 -0.7071067812" material="anymal_black"/>
      <geom class="collision" type="cylinder" size="0.09 0.055" pos="-0.4695 -0.07 0" quat="0 0.7071067812 0 -0.7071067812"/>
      <geom class="visual" type="cylinder" size="0.09 0.055" pos="-0.4695 0.07 0" quat="0 0.7071067812 0 -0.7071067812" material="anymal_black"/>
      <geom class="collision" type="cylinder" size="0.09 0.055" pos="-0.4695 0.07 0" quat="0 0.7071067812 0 -0.7071067812"/>
      <geom class="visual" type="box" size="0.012 0.012 0.005" pos="0.2488 0.00835 0.05128" quat="0.7071067812 0 0 0.7071067812" material="anymal_black"/>
      <geom class="collision" type="box" size="0.012 0.012 0.005" pos="0.2488 0.00835 0.05128" quat="0.7071067812 0 0 0.7071067812"/>
      <geom class="visual" type="cylinder" size="0.07 0.06" pos="-0.364 0 0.1335" material="anymal_black"/>
      <geom class="collision" type="cylinder" size="0.07 0.06" pos="-0.364 0 0.1335"/>

      <!-- ===================== LF leg ===================== -->
      <!-- LF_HIP: reference LF_HIP + LF_hip_fixed + the HFE drive -->
      <body name="LF_HIP" pos="0.2999 0.104 0"
            quat="0.25881904510324244 0.96592582628887491 0 0">
        <joint name="LF_HAA" axis="1 0 0" range="-0.72 0.49"/>
        <inertial pos="0.056660625673991612 -0.015293968803304027 -0.0082978431652548593" mass="2.7810000000000001"
                  quat="0.98227215915882959 0.18615034566812136 0.02151292455116029 -0.0051621920098159444"
                  diaginertia="0.0032908134218781709 0.0049186770755462626 0.0058572890710134858"/>
        <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0599 -0.0119598108 -0.006905" quat="0.3535533906 0.6123724357 -0.6123724357 0.3535533906" material="anymal_black"/>
        <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0599 -0.0119598108 -0.006905" quat="0.3535533906 0.6123724357 -0.6123724357 0.3535533906"/>
        <!-- LF_THIGH: reference LF_THIGH + LF_thigh_fixed + the KFE drive -->
        <body name="LF_THIGH" pos="0.059900000000000002 -0.07258158909111119 -0.041905000000108453"
              quat="0.1830127018931777 -0.68301270189375474 0.68301270189041041 0.18301270189228158">
          <joint name="LF_HFE" axis="1 0 0" range="-9.42477796077 9.42477796077"/>
          <inertial pos="0.030814718332790626 4.6499511915559621e-05 -0.24569573428850536" mass="3.0709999999999997"
                    quat="0.99316583569678507 -0.0051524447514651635 -0.080659104122893149 0.084197292354814365"
                    diaginertia="0.030249983131844339 0.029894289475626914 0.0041846547699693794"/>
          <geom class="visual" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 -0.5 -0.5" material="anymal_grey"/>
          <geom class="collision" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 -0.5 -0.5"/>
          <geom class="visual" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 -0.7071067812" material="anymal_grey"/>
          <geom class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 -0.7071067812"/>
          <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0" material="anymal_black"/>
          <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0"/>
          <!-- LF_SHANK: reference LF_SHANK + LF_shank_fixed + the FOOT inertia -->
          <body name="LF_SHANK" pos="0.1003 4.9112786267271881e-13 -0.28499999999999998"
                quat="1 0 0 0">
            <joint name="LF_KFE" axis="1 0 0" range="-9.42477796077 9.42477796077"/>
            <inertial pos="0.0054619992525347287 -0.061252769450365833 -0.080659781108731857" mass="0.58841999999999994"
                      quat="0.99293398375397157 -0.11590379168626859 -0.0010548659866525516 -0.025442135070865783"
                      diaginertia="0.010163657162232593 0.0092383755596489921 0.0011192726168679965"/>
            <geom class="visual" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 -0.5 -0.5" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 -0.5 -0.5"/>
            <geom class="visual" type="box" size="0.057499 0.03375 0.02" pos="0.02 -0.057499 0" quat="0.5 0.5 -0.5 -0.5" material="anymal_grey"/>
            <geom class="collision" type="box" size="0.057499 0.03375 0.02" pos="0.02 -0.057499 0" quat="0.5 0.5 -0.5 -0.5"/>
            <geom class="visual" type="cylinder" size="0.0175 0.141252" pos="0.01305 -0.08795 -0.168985" quat="0.7071067812 0 0 -0.7071067812" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.0175 0.141252" pos="0.01305 -0.08795 -0.168985" quat="0.7071067812 0 0 -0.7071067812"/>
            <!-- Massless contact body at the reference FOOT frame. -->
            <body name="LF_FOOT" pos="0.013050000000430656 -0.087949999999936093 -0.33796999999999999"
                  quat="0.70710678118827874 0 0 -0.70710678118481629">
              <site name="LF_FOOT" pos="0 0 0"/>
              <!-- Touch sensor volume: the foot sphere plus 2 mm. -->
              <site name="LF_FOOT_touch" type="sphere" pos="0 0 0.0225" size="0.032" rgba="0.1 0.8 0.1 0.2"/>
              <geom class="visual" type="sphere" size="0.03" pos="0 0 0.0225" material="anymal_black"/>
              <geom name="LF_FOOT" class="foot" type="sphere" size="0.03" pos="0 0 0.0225"/>
            </body>
          </body>
        </body>
      </body>

      <!-- ===================== RF leg ===================== -->
      <!-- RF_HIP: reference RF_HIP + RF_hip_fixed + the HFE drive -->
      <body name="RF_HIP" pos="0.2999 -0.104 0"
            quat="0.25881904510324244 -0.96592582628887491 0 0">
        <joint name="RF_HAA" axis="1 0 0" range="-0.49 0.72"/>
        <inertial pos="0.056763322545620533 0.015293968803303592 -0.0082978431652546061" mass="2.7810000000000001"
                  quat="0.98226766790803222 -0.18612799205899355 -0.021915297225931888 -0.005130195132944505"
                  diaginertia="0.0032906361834464993 0.004920503956818225 0.0058592814289497776"/>
        <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0599 0.0119598108 -0.006905" quat="0.3535533906 -0.6123724357 -0.6123724357 -0.3535533906" material="anymal_black"/>
        <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0599 0.0119598108 -0.006905" quat="0.3535533906 -0.6123724357 -0.6123724357 -0.3535533906"/>
        <!-- RF_THIGH: reference RF_THIGH + RF_thigh_fixed + the KFE drive -->
        <body name="RF_THIGH" pos="0.059900000000000002 0.07258158909111119 -0.041905000000108453"
              quat="0.1830127018931777 0.68301270189375474 0.68301270189041041 -0.18301270189228158">
          <joint name="RF_HFE" axis="-1 0 0" range="-9.42477796077 9.42477796077"/>
          <inertial pos="0.030814718332790626 4.6499511203945423e-05 -0.24569573428850536" mass="3.0709999999999997"
                    quat="0.99277488735606956 -0.0051273497536911267 -0.080668460753232571 0.088681073287094972"
                    diaginertia="0.030251134467693976 0.029893287878019724 0.0041845050317268085"/>
          <geom class="visual" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 0.5 0.5" material="anymal_grey"/>
          <geom class="collision" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 0.5 0.5"/>
          <geom class="visual" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 0.7071067812" material="anymal_grey"/>
          <geom class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 0.7071067812"/>
          <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0" material="anymal_black"/>
          <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0"/>
          <!-- RF_SHANK: reference RF_SHANK + RF_shank_fixed + the FOOT inertia -->
          <body name="RF_SHANK" pos="0.1003 -4.9112786267271881e-13 -0.28499999999999998"
                quat="1 0 0 0">
            <joint name="RF_KFE" axis="-1 0 0" range="-9.42477796077 9.42477796077"/>
            <inertial pos="0.0054619992525347287 0.061252769450365833 -0.080659781108731857" mass="0.58841999999999994"
                      quat="0.99293398375397157 0.11590379168626859 -0.0010548659866525516 0.025442135070865783"
                      diaginertia="0.010163657162232593 0.0092383755596489921 0.0011192726168679965"/>
            <geom class="visual" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 0.5 0.5" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 0.5 0.5"/>
            <geom class="visual" type="box" size="0.057499 0.03375 0.02" pos="0.02 0.057499 0" quat="0.5 0.5 0.5 0.5" material="anymal_grey"/>
            <geom class="collision" type="box" size="0.057499 0.03375 0.02" pos="0.02 0.057499 0" quat="0.5 0.5 0.5 0.5"/>
            <geom class="visual" type="cylinder" size="0.0175 0.141252" pos="0.01305 0.08795 -0.168985" quat="0.7071067812 0 0 0.7071067812" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.0175 0.141252" pos="0.01305 0.08795 -0.168985" quat="0.7071067812 0 0 0.7071067812"/>
            <!-- Massless contact body at the reference FOOT frame. -->
            <body name="RF_FOOT" pos="0.013050000000430656 0.087949999999936093 -0.33796999999999999"
                  quat="0.70710678118827874 0 0 0.70710678118481629">
              <site name="RF_FOOT" pos="0 0 0"/>
              <!-- Touch sensor volume: the foot sphere plus 2 mm. -->
              <site name="RF_FOOT_touch" type="sphere" pos="0 0 0.0225" size="0.032" rgba="0.1 0.8 0.1 0.2"/>
              <geom class="visual" type="sphere" size="0.03" pos="0 0 0.0225" material="anymal_black"/>
              <geom name="RF_FOOT" class="foot" type="sphere" size="0.03" pos="0 0 0.0225"/>
            </body>
          </body>
        </body>
      </body>

      <!-- ===================== LH leg ===================== -->
      <!-- LH_HIP: reference LH_HIP + LH_hip_fixed + the HFE drive -->
      <body name="LH_HIP" pos="-0.2999 0.104 0"
            quat="2.6764879543775668e-14 -9.9887890315533184e-14 -0.96592582628887491 0.25881904510324244">
        <joint name="LH_HAA" axis="-1 0 0" range="-0.72 0.49"/>
        <inertial pos="0.056763322546076259 0.015293968803292287 -0.0082978431652548593" mass="2.7810000000000001"
                  quat="0.98226766790814968 -0.18612799205836825 -0.021915297225721279 -0.0051301951340408432"
                  diaginertia="0.0032906361834456493 0.0049205039568269949 0.0058592814289580193"/>
        <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0599 0.0119598108 -0.006905" quat="0.3535533906 -0.6123724357 -0.6123724357 -0.3535533906" material="anymal_black"/>
        <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0599 0.0119598108 -0.006905" quat="0.3535533906 -0.6123724357 -0.6123724357 -0.3535533906"/>
        <!-- LH_THIGH: reference LH_THIGH + LH_thigh_fixed + the KFE drive -->
        <body name="LH_THIGH" pos="0.059900000000015011 0.072581589091098797 -0.041905000000108453"
              quat="0.18301270189226268 0.68301270189048113 0.68301270189368424 -0.18301270189319666">
          <joint name="LH_HFE" axis="1 0 0" range="-9.42477796077 9.42477796077"/>
          <inertial pos="0.030814718332790626 4.6499511915559621e-05 -0.24569573428850536" mass="3.0709999999999997"
                    quat="0.99277488735485431 -0.0051273497530816732 -0.08066846075330783 0.088681073300664437"
                    diaginertia="0.030251134467697588 0.029893287878016879 0.0041845050317261909"/>
          <geom class="visual" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 -0.5 -0.5" material="anymal_grey"/>
          <geom class="collision" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 -0.5 -0.5"/>
          <geom class="visual" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 -0.7071067812" material="anymal_grey"/>
          <geom class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 -0.7071067812"/>
          <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0" material="anymal_black"/>
          <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0"/>
          <!-- LH_SHANK: reference LH_SHANK + LH_shank_fixed + the FOOT inertia -->
          <body name="LH_SHANK" pos="0.1003 4.9112786267271881e-13 -0.28499999999999998"
                quat="1 0 0 0">
            <joint name="LH_KFE" axis="1 0 0" range="-9.42477796077 9.42477796077"/>
            <inertial pos="0.0054619992519348692 0.061252769450419325 -0.080659781108731857" mass="0.58841999999999994"
                      quat="0.99293398375384689 0.11590379168627374 -0.0010548659860850275 0.025442135075727838"
                      diaginertia="0.010163657162232591 0.0092383755596489939 0.0011192726168679969"/>
            <geom class="visual" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 -0.5 -0.5" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 -0.5 -0.5"/>
            <geom class="visual" type="box" size="0.057499 0.03375 0.02" pos="0.02 0.057499 0" quat="0.5 0.5 -0.5 -0.5" material="anymal_grey"/>
            <geom class="collision" type="box" size="0.057499 0.03375 0.02" pos="0.02 0.057499 0" quat="0.5 0.5 -0.5 -0.5"/>
            <geom class="visual" type="cylinder" size="0.0175 0.141252" pos="0.01305 0.08795 -0.168985" quat="0.7071067812 0 0 -0.7071067812" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.0175 0.141252" pos="0.01305 0.08795 -0.168985" quat="0.7071067812 0 0 -0.7071067812"/>
            <!-- Massless contact body at the reference FOOT frame. -->
            <body name="LH_FOOT" pos="0.013049999999569345 0.087950000000063908 -0.33796999999999999"
                  quat="0.70710678118827874 0 0 -0.70710678118481629">
              <site name="LH_FOOT" pos="0 0 0"/>
              <!-- Touch sensor volume: the foot sphere plus 2 mm. -->
              <site name="LH_FOOT_touch" type="sphere" pos="0 0 0.0225" size="0.032" rgba="0.1 0.8 0.1 0.2"/>
              <geom class="visual" type="sphere" size="0.03" pos="0 0 0.0225" material="anymal_black"/>
              <geom name="LH_FOOT" class="foot" type="sphere" size="0.03" pos="0 0 0.0225"/>
            </body>
          </body>
        </body>
      </body>

      <!-- ===================== RH leg ===================== -->
      <!-- RH_HIP: reference RH_HIP + RH_hip_fixed + the HFE drive -->
      <body name="RH_HIP" pos="-0.2999 -0.104 0"
            quat="2.6764879543775668e-14 9.9887890315533184e-14 0.96592582628887491 0.25881904510324244">
        <joint name="RH_HAA" axis="-1 0 0" range="-0.49 0.72"/>
        <inertial pos="0.05666062567444103 -0.015293968803315313 -0.0082978431652546061" mass="2.7810000000000001"
                  quat="0.98227215915871346 0.18615034566875721 0.021512924551189794 -0.0051621920088542562"
                  diaginertia="0.0032908134218790556 0.0049186770755535354 0.0058572890710212652"/>
        <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0599 -0.0119598108 -0.006905" quat="0.3535533906 0.6123724357 -0.6123724357 0.3535533906" material="anymal_black"/>
        <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0599 -0.0119598108 -0.006905" quat="0.3535533906 0.6123724357 -0.6123724357 0.3535533906"/>
        <!-- RH_THIGH: reference RH_THIGH + RH_thigh_fixed + the KFE drive -->
        <body name="RH_THIGH" pos="0.059899999999984993 -0.072581589091123583 -0.041905000000108453"
              quat="0.18301270189230046 -0.68301270189033969 0.68301270189382546 0.18301270189315874">
          <joint name="RH_HFE" axis="-1 0 0" range="-9.42477796077 9.42477796077"/>
          <inertial pos="0.030814718332790626 4.6499511203945423e-05 -0.24569573428850536" mass="3.0709999999999997"
                    quat="0.99316583569794814 -0.0051524447520657777 -0.080659104122822373 0.084197292341125204"
                    diaginertia="0.030249983131840848 0.029894289475629724 0.0041846547699699249"/>
          <geom class="visual" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 0.5 0.5" material="anymal_grey"/>
          <geom class="collision" type="cylinder" size="0.065 0.04" pos="0.04 0 0" quat="0.5 0.5 0.5 0.5"/>
          <geom class="visual" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 0.7071067812" material="anymal_grey"/>
          <geom class="collision" type="box" size="0.0375 0.03 0.1413135" pos="0.03 0 -0.1413135" quat="0.7071067812 0 0 0.7071067812"/>
          <geom class="visual" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0" material="anymal_black"/>
          <geom class="collision" type="cylinder" size="0.05 0.07" pos="0.0303 0 -0.285" quat="0.7071067812 0 0.7071067812 0"/>
          <!-- RH_SHANK: reference RH_SHANK + RH_shank_fixed + the FOOT inertia -->
          <body name="RH_SHANK" pos="0.1003 -4.9112786267271881e-13 -0.28499999999999998"
                quat="1 0 0 0">
            <joint name="RH_KFE" axis="-1 0 0" range="-9.42477796077 9.42477796077"/>
            <inertial pos="0.0054619992519348692 -0.061252769450419325 -0.080659781108731857" mass="0.58841999999999994"
                      quat="0.99293398375384689 -0.11590379168627374 -0.0010548659860850275 -0.025442135075727838"
                      diaginertia="0.010163657162232591 0.0092383755596489939 0.0011192726168679969"/>
            <geom class="visual" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 0.5 0.5" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.06 0.02" pos="0.02 0 0" quat="0.5 0.5 0.5 0.5"/>
            <geom class="visual" type="box" size="0.057499 0.03375 0.02" pos="0.02 -0.057499 0" quat="0.5 0.5 0.5 0.5" material="anymal_grey"/>
            <geom class="collision" type="box" size="0.057499 0.03375 0.02" pos="0.02 -0.057499 0" quat="0.5 0.5 0.5 0.5"/>
            <geom class="visual" type="cylinder" size="0.0175 0.141252" pos="0.01305 -0.08795 -0.168985" quat="0.7071067812 0 0 0.7071067812" material="anymal_grey"/>
            <geom class="collision" type="cylinder" size="0.0175 0.141252" pos="0.01305 -0.08795 -0.168985" quat="0.7071067812 0 0 0.7071067812"/>
            <!-- Massless contact body at the reference FOOT frame. -->
            <body name="RH_FOOT" pos="0.013049999999569345 -0.087950000000063908 -0.33796999999999999"
                  quat="0.70710678118827874 0 0 0.70710678118481629">
              <site name="RH_FOOT" pos="0 0 0"/>
              <!-- Touch sensor volume: the foot sphere plus 2 mm. -->
              <site name="RH_FOOT_touch" type="sphere" pos="0 0 0.0225" size="0.032" rgba="0.1 0.8 0.1 0.2"/>
              <geom class="visual" type="sphere" size="0.03" pos="0 0 0.0225" material="anymal_black"/>
              <geom name="RH_FOOT" class="foot" type="sphere" size="0.03" pos="0 0 0.0225"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Torque motors in leg order LF, RF, LH, RH x HAA, HFE, KFE (the controller's order). -->
  <actuator>
    <motor class="anymal" name="LF_HAA" joint="LF_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="LF_HFE" joint="LF_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="LF_KFE" joint="LF_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="RF_HAA" joint="RF_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="RF_HFE" joint="RF_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="RF_KFE" joint="RF_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="LH_HAA" joint="LH_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="LH_HFE" joint="LH_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="LH_KFE" joint="LH_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="RH_HAA" joint="RH_HAA" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="RH_HFE" joint="RH_HFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
    <motor class="anymal" name="RH_KFE" joint="RH_KFE" gear="1" ctrllimited="true" ctrlrange="-80 80"/>
  </actuator>

  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <velocimeter name="imu_linvel" site="imu"/>
    <touch name="LF_FOOT_touch" site="LF_FOOT_touch"/>
    <touch name="RF_FOOT_touch" site="RF_FOOT_touch"/>
    <touch name="LH_FOOT_touch" site="LH_FOOT_touch"/>
    <touch name="RH_FOOT_touch" site="RH_FOOT_touch"/>
  </sensor>
</mujoco>
