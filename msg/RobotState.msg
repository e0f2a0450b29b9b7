# Ground-truth robot state of the simulator at one instant, in the project's coordinates
# (include/legged_nmpc/sim/mujoco_sim.h, DESIGN.md section 2). Published at every simulator
# step; the controllers run on it (the standard sensor_msgs/nav_msgs topics are for tools).
#
# header.stamp: sim time of the state; frame_id "world".
uint8 TORQUE_COMMAND = 0             # the controller's command was applied
uint8 TORQUE_DAMPING_NO_COMMAND = 1  # no command yet: joints damped
uint8 TORQUE_DAMPING_STALE = 2       # the latest command was older than the timeout: damped
uint8 TORQUE_DAMPING_REJECTED = 3    # the command had NaN/inf or a wrong size/names: damped
Header header
float64[18] q           # [p_WB (m), theta_WB ZYX (yaw, pitch, roll) (rad), q_j (rad)]
float64[18] v           # [v_WB world (m/s), omega_WB world (rad/s), v_j (rad/s)]
float64[12] tau         # joint torques commanded for the step that ended here (N m)
uint8 torque_source     # how tau was chosen (TORQUE_*)
bool[4] foot_contact    # per leg LF, RF, LH, RH, during the step that ended here
int32 non_foot_contacts # robot geoms other than the feet touching the floor (> 0: fallen)
