# One MPC solution (the C++ class legged_nmpc::Policy), flattened. See include/legged_nmpc/mpc/policy.h.
#
# N intervals, nodes t_0 < ... < t_N; the WBC evaluates
#   x*(t) = linear interpolation of states, u*(t) = inputs[k], K(t) = gains[k] on [t_k, t_k+1).
# State s (24) = [v_com, L_com/m, p_WB, theta_WB ZYX, q_j]; input u (24) = [f_LF, f_RF, f_LH,
# f_RH (world, N), v_j]  (include/legged_nmpc/ocp/state_input_layout.h).
#
# header.stamp: sim time of the state the solve started from; frame_id "world".
Header header
uint32 horizon      # N
uint32 state_dim    # 24
uint32 input_dim    # 24
float64[] times     # N + 1 node times (s)
float64[] states    # (N + 1) * state_dim, node-major (states[k * state_dim + i] = x_k[i])
float64[] inputs    # N * input_dim, interval-major
uint8[] contacts    # N contact flags, bit leg (LF = 1, RF = 2, LH = 4, RH = 8)
# N * input_dim * state_dim, gains[(k * input_dim + r) * state_dim + c] = K_k(r, c); empty when
# the MPC does not send its feedback gains.
float64[] gains
bool valid          # false until an MPC solve filled the policy
