<launch>
  <!-- The main job: MuJoCo + MPC + WBC through ROS. The robot stands for stand_time seconds,
       then trots at the command (vx, vy, wz). With duration > 0 the run_monitor ends the launch
       after that many seconds of sim time (or at a fall) and prints the metrics summary of the
       scenario runner. Drive it with `rosrun legged_nmpc teleop_keyboard` in another terminal.
       pacing: realtime (wall-clock, the demo) or lockstep (the simulator waits for the
       controllers: deterministic, used by rostest). The controllers run on the state estimate
       of the wbc node (robot_state); the simulator's truth is on ground_truth / odom and the
       tf frame base_ground_truth, for tools only. -->
  <arg name="rviz" default="false"/>
  <arg name="gait" default="trot"/>
  <arg name="vx" default="0.5"/>
  <arg name="vy" default="0.0"/>
  <arg name="wz" default="0.0"/>
  <arg name="duration" default="0"/>
  <arg name="pacing" default="realtime"/>
  <arg name="stand_time" default="0.5"/>
  <arg name="summary_file" default=""/>
  <!-- The state estimator the controllers run on (inside the wbc node): invariant_ekf |
       linear_kf | ground_truth (comparisons only); "" = config/anymal_c/estimator.yaml's. -->
  <arg name="estimator" default=""/>
  <!-- true: the simulator's sensors go through the sensor model of config/anymal_c/sensors.yaml
       (noise, biases, quantization); false: they report the truth. -->
  <arg name="sensor_noise" default="false"/>
  <!-- false in the rostest that kills the mpc node to check the wbc safe mode -->
  <arg name="mpc_required" default="true"/>

  <param name="/use_sim_time" value="true"/>
  <include file="$(find legged_nmpc)/launch/description.launch"/>

  <node pkg="legged_nmpc" type="mujoco_sim_node" name="mujoco_sim" required="true" output="screen">
    <param name="pacing" value="$(arg pacing)"/>
    <param name="sensor_noise" value="$(arg sensor_noise)"/>
  </node>
  <node pkg="legged_nmpc" type="wbc_node" name="wbc" required="true" output="screen">
    <param name="pacing" value="$(arg pacing)"/>
    <param name="estimator" type="str" value="$(arg estimator)"/>
  </node>
  <node pkg="legged_nmpc" type="mpc_node" name="mpc" required="$(arg mpc_required)" output="screen">
    <param name="pacing" value="$(arg pacing)"/>
    <param name="gait" value="$(arg gait)"/>
    <param name="vx" value="$(arg vx)"/>
    <param name="vy" value="$(arg vy)"/>
    <param name="wz" value="$(arg wz)"/>
    <param name="stand_time" value="$(arg stand_time)"/>
  </node>
  <node if="$(eval float(arg('duration')) > 0)" pkg="legged_nmpc" type="run_monitor"
        name="run_monitor" required="true" output="screen">
    <param name="duration" value="$(arg duration)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find legged_nmpc)/config/rviz/trot.rviz"/>
</launch>
