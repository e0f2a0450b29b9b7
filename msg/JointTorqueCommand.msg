# Joint torque command (whole-body controller -> simulator or robot).
#
# header.stamp: the (sim) time of the robot state the torques were computed from. In lockstep
#   pacing the simulator applies a command only when this stamp equals its current time, and in
#   real-time pacing it rejects commands older than its timeout.
# name:   joint names, leg order LF, RF, LH, RH and HAA, HFE, KFE within a leg (12 entries).
# effort: joint torques (N m), same order as name.
Header header
string[] name
float64[] effort
