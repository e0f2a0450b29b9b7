# ANYmal C: the names that tie the URDF to the controller's conventions (DESIGN.md §2).
# Leg order is the order of this list and is used everywhere: LF, RF, LH, RH.
urdf: ../../urdf/anymal_c.urdf     # relative to this file
base_link: base
legs:
  - {name: LF, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}
  - {name: RF, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}
  - {name: LH, joints: [LH_HAA, LH_HFE, LH_KFE], foot: LH_FOOT}
  - {name: RH, joints: [RH_HAA, RH_HFE, RH_KFE], foot: RH_FOOT}
# Standing posture, per leg HAA, HFE, KFE, in leg order (rad). Statically balanced: the CoM lies
# above the centroid of the feet, so equal forces m*g/4 (the stance reference of the OCP) hold
# the robot without a net torque. Derived from the reference toolbox's default joint state
# (shared/reference/ocs2_defaults.md: HAA -+0.25, HFE +-0.60, KFE -+0.85), at which the CoM is
# 9.0 mm behind and 0.09 mm right of that centroid, by moving all four feet 10.18 mm back and
# 0.10 mm right at unchanged heights (include/legged_nmpc/model/standing_posture.h;
# test/model/standing_posture_test.cpp checks that these numbers are its result, to 1e-9 rad).
# Departure from the reference: HFE +0.019..+0.020 rad, KFE -0.0003..-0.0016 rad, HAA -0.0002.
default_joint_positions: [-0.2501833717,  0.6190455263, -0.8503883411,
                           0.2498166234,  0.6189703320, -0.8502566254,
                          -0.2501833717, -0.5803746160,  0.8485764032,
                           0.2498166234, -0.5803008688,  0.8484445672]
nominal_base_height: 0.575         # m, base origin above flat ground when standing
