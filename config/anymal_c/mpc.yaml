# Receding-horizon loop of ANYmal C (include/legged_nmpc/mpc/mpc_settings.h documents every key;
# all keys are required). The OCP itself (horizon, weights, command limits, centroidal model) is
# in task.yaml.
rate_hz: 100                 # MPC updates per second
initial_sqp_iterations: 10   # first update (standing guess): converge before the first use
sqp:                         # the SQP of every update (include/legged_nmpc/solver/sqp_settings.h)
  max_iterations: 1          # per update: 1 = real-time iteration
  num_threads: 1             # per-node threads (results do not depend on it)
  use_feedback_policy: false # put the Riccati gains K into the policy: needed only when the WBC
                             # applies them (wbc.yaml use_feedback_gains); computing and copying
                             # N 24x24 gains per update costs ~5 % of the closed loop otherwise
  delta_tol: 1.0e-4          # converged: RMS of the accepted step below this
  cost_tol: 1.0e-4           # ... or cost change below this with theta < line_search.g_min
  verbose: false             # one line per iteration on stdout (allocates: off in the loop)
  line_search:               # filter line search (paper Algorithm 1)
    g_max: 1.0e-2            # theta_max: above it only a constraint decrease is accepted
    g_min: 1.0e-6            # theta_min: below it (both points) the Armijo test applies
    armijo_factor: 1.0e-4    # eta of the Armijo condition
    gamma_c: 1.0e-6          # gamma_theta = gamma_phi, required fractional decrease
    alpha_decay: 0.5         # backtracking factor
    alpha_min: 1.0e-4        # smallest step length tried
latency_mode: fixed          # fixed | measured (closed loop: when a policy becomes available)
latency_ms: 10.0             # fixed latency: the state at t is acted on from t + 10 ms
initial_gait: stance         # gait clock at start-up
gait_switch_lead_time: 0.3   # s: a gait requested at t starts at the first cycle boundary of the
                             # running gait at or after t + 0.3 s, so the plan sees it coming
                             # (with 0 s notice dynamic_walk -> pace dipped the base 6 cm)
command_acceleration:        # bounds on the change of the command the MPC tracks (> 0; 0 is an
                             # error, not "off"): it moves toward the requested command by at most
  linear: 2.0                # m/s^2 on (v_x, v_y) as a 2-vector, and
  yaw: 2.0                   # rad/s^2 on w_z, times the time since the previous update. As steps,
                             # full-speed reversals of v_x and w_z together fell; a sweep put the
                             # fall edge at linear 5-6 m/s^2 (yaw barely mattered): 2 keeps the
                             # base within 1 cm of nominal and reaches 1 m/s from rest in 0.5 s
external_force_estimate:     # integral action on the CoM velocity: the force at the CoM that the
                             # last plan did not explain (measured minus planned v_com, times
  gain: 0.05                 # m / plan age) is taken in with this fraction per update (0 = off)
  max_horizontal: 60.0       # N, bound on |f_x|, |f_y|
  max_vertical: 250.0        # N, bound on |f_z|. With it a +15 / +20 kg payload stays up (fell
                             # at 4.0 s without) and the trot tracks 0.503 m/s for 0.5 (was 0.479)
