<!--
  Simulation scene: the ANYmal C model (urdf/anymal_c.xml) on a flat floor. Everything
  robot-specific (options, contacts, sensors, motors) lives in anymal_c.xml; this file only adds
  the world: a checkered floor plane (default contact parameters; the robot's geoms have the
  higher priority, so their friction and solver parameters apply), a sky box and lights.
-->
<mujoco model="anymal_c_scene">
  <include file="anymal_c.xml"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <!-- Offscreen buffer large enough for 1280x720 video frames. -->
    <global azimuth="120" elevation="-20" offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0"
             width="512" height="3072"/>
    <texture name="checker" type="2d" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="floor" texture="checker" texuniform="true" texrepeat="5 5" reflectance="0.2"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 5" dir="0 0 -1" directional="true" castshadow="true"/>
    <light name="spot" pos="0 -2 4" dir="0 0.5 -1" diffuse="0.4 0.4 0.4" mode="trackcom"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="floor"/>
  </worldbody>
</mujoco>
