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
# above the centroid of the feet along x, so equal forces m*g/4 (the stance reference of the
# OCP) hold the robot without a pitch torque, with every foot frame AND every contact sphere at
# the same height (the spheres touch the floor together in MuJoCo). Derived from the reference
# toolbox's default joint state (shared/reference/ocs2_defaults.md: HAA -+0.25, HFE +-0.60,
# KFE -+0.85), at which the CoM is 9.0 mm behind that centroid, by moving all four feet 10.4 mm
# back at unchanged heights (include/legged_nmpc/model/standing_posture.h with the URDF's foot
# spheres; test/model/standing_posture_test.cpp checks that these numbers are its result, to
# 1e-9 rad). Departure from the reference: HAA -+0.016 (front feet out, hind feet in), HFE
# +0.022..+0.024, KFE -0.006..-0.008 rad; left/right mirror symmetry kept (the URDF's lateral
# CoM offset of 0.09 mm stays).
default_joint_positions: [-0.2657333554,  0.6223737451, -0.8555327389,
                           0.2657333554,  0.6223737451, -0.8555327389,
                          -0.2332335580, -0.5762758244,  0.8419441008,
                           0.2332335580, -0.5762758244,  0.8419441008]
nominal_base_height: 0.575         # m, base origin above flat ground when standing
