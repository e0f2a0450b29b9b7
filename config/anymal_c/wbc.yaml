# Whole-body controller of ANYmal C (include/legged_nmpc/control/wbc_settings.h documents every
# key; all keys are required). Gains are per joint type, ordered [HAA, HFE, KFE].

# Swing legs (paper eq. 12): PD on the planned joint positions/velocities.
swing:
  kp: [300.0, 300.0, 300.0]   # N·m/rad
  kd: [8.0, 8.0, 8.0]         # N·m·s/rad
# Stance legs: low-gain PD on the planned joints on top of tau = b_j − J_legᵀ f (eq. 11).
stance:
  kp: [40.0, 40.0, 40.0]
  kd: [2.0, 2.0, 2.0]
use_feedback_gains: false      # u = u* + K (s_meas − s*) with the MPC's gains (see header)
policy_validity: 0.05          # s the policy may be used before t_0 / after t_N
max_policy_age: 0.25           # s after t_0 at which the policy is stale
transition_time: 0.01          # s, stance-weight ramp at contact changes (0 = switch at once)
leg_dynamics_feedforward: true # add the joint rows of b(q, v) (RNEA) on every leg
swing_acceleration_feedforward: true  # add M_leg a*_j on swing legs (a* from the plan's v_j)
use_measured_contacts: false   # false: a planned-stance foot pushes with the planned force even
                               # before it touches (closed loop: the OCP's swing constraint is on
                               # v_z only, a late foot would otherwise hover above the ground)
# No usable policy: PD to the held posture (measured on entry → default in blend_time) + m·g/n.
safe_mode:
  kp: [100.0, 100.0, 100.0]
  kd: [3.0, 3.0, 3.0]
  blend_time: 1.0              # s
torque_limit: urdf             # 'urdf' (effort limits, ANYmal C: 80 N·m) or a number in N·m
