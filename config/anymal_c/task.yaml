# The locomotion optimal control problem of ANYmal C (paper §2–4; numbers from the reference
# toolbox's defaults and docs/method_notes.md). Read strictly by loadTaskSettings
# (include/legged_nmpc/ocp/task_settings.h): every key is required, unknown keys are errors.
horizon: 1.0          # T (s)
time_step: 0.015      # dt (s): N = round(T / dt) = 67 intervals, a node at every mode switch
centroidal_model: full   # srbd (single rigid body, inertia frozen at the standing posture) | full.
                         # Full: in the closed loop the single rigid body misses the swing legs'
                         # momentum (the 0.5 m/s trot pitched 0.03 rad nose-down and walked 14 %
                         # too fast); full tracks within 6 % for ~10 % more CPU per update

cost:
  # Q (diagonal, paper Tables 4-6), same at the terminal node (eq. 7).
  state_weights:
    com_velocity: [15.0, 15.0, 30.0]            # v_com (m/s)
    angular_momentum: [5.0, 10.0, 10.0]         # L_com / m (m^2/s)
    base_position: [500.0, 500.0, 500.0]        # p_WB (m)
    base_orientation: [100.0, 200.0, 200.0]     # theta ZYX = (yaw, pitch, roll) (rad)
    joint_positions: [20.0, 20.0, 20.0,  20.0, 20.0, 20.0,      # LF, RF (HAA, HFE, KFE)
                      20.0, 20.0, 20.0,  20.0, 20.0, 20.0]      # LH, RH
  # R (paper Tables 7-8) times `scaling` (ERRATA 3). The foot-velocity weights act on the foot
  # velocity relative to the base and are mapped to joint velocities through the leg Jacobian at
  # the standing posture, R_vj = J^T R_foot J per leg (ERRATA 4).
  input_weights:
    scaling: 1.0e-3
    contact_forces: [1.0, 1.0, 1.0,  1.0, 1.0, 1.0,  1.0, 1.0, 1.0,  1.0, 1.0, 1.0]
    foot_velocities: [5000.0, 5000.0, 5000.0,  5000.0, 5000.0, 5000.0,
                      5000.0, 5000.0, 5000.0,  5000.0, 5000.0, 5000.0]

# Relaxed log-barrier of every soft constraint (eq. 16; ERRATA 2: "0.1" of Table 3 is this mu).
barrier:
  mu: 0.1
  delta: 5.0
  # Subtract each barrier's tangent at the tracking reference (soft_constraints.h), so that a
  # feasible reference stays optimal: without it the friction-cone barrier pushes every stance
  # force up by ~mu/f_z against R and a standing plan bobs (joint velocities ~5e-3 rad/s).
  recentering: true

# Regularized friction cone of stance feet: mu_c f_z - sqrt(f_x^2 + f_y^2 + eps) >= 0.
friction_cone:
  friction_coefficient: 0.5
  regularization: 25.0    # eps (N^2)
  curvature: gauss_newton # gauss_newton (eq. 23) | exact (adds B' * Hessian of the cone, PSD)

# Joint limits of the URDF as soft constraints (eq. 10).
joint_limits:
  position: true
  velocity: true

# Swing-foot height references (cubic splines, eq. 8b).
swing_trajectory:
  liftoff_velocity: 0.2
  touchdown_velocity: -0.4
  swing_height: 0.1
  swing_time_scale: 0.15
  touchdown_after_horizon: 0.2
  # k_p (1/s) of the swing normal-velocity constraint v_z = v_ref + k_p (z_ref - z_foot): a
  # swing foot off its height profile returns to it with time constant 1/k_p instead of
  # landing early or late. 0 = the paper's eq. (8b) (and the reference toolbox's ANYmal default).
  position_error_gain: 20.0

# Velocity commands are clamped to these (heading frame).
commands:
  max_forward_velocity: 1.0   # |v_x| (m/s)
  max_lateral_velocity: 0.5   # |v_y| (m/s)
  max_yaw_rate: 1.0           # |w_z| (rad/s)
