<launch>
  <!-- The robot description on the parameter server + robot_state_publisher for the leg tf.
       Included by the demo launch files; on its own useful to inspect the model in rviz. -->
  <arg name="urdf" default="$(find legged_nmpc)/urdf/anymal_c.urdf"/>
  <param name="robot_description" textfile="$(arg urdf)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="100.0"/>
  </node>
</launch>
