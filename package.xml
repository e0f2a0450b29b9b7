<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>legged_nmpc</name>
  <version>0.1.0</version>
  <description>
    Nonlinear model predictive control for legged robots: hand-written rigid-body and centroidal
    models, a structure-exploiting Riccati QP with constraint projection, a Gauss-Newton SQP with
    a filter line search, and ROS 1 nodes that make a simulated ANYmal C trot in MuJoCo 2.2.
  </description>
  <maintainer email="dev@legged-nmpc.org">legged_nmpc developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>cmake</buildtool_depend>

  <build_depend>message_generation</build_depend>

  <depend>eigen</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <depend>suitesparse</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2_ros</depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <build_type>catkin</build_type>
  </export>
</package>
