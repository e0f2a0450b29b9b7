# ANYmal C: the names that tie the URDF to the controller's conventions (DESIGN.md §2).
# Leg order is the order of this list and is used everywhere: LF, RF, LH, RH.
urdf: ../../urdf/anymal_c.urdf     # relative to this file
base_link: base
legs:
  - {name: LF, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}
  - {name: RF, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}
  - {name: LH, joints: [LH_HAA, LH_HFE, LH_KFE], foot: LH_FOOT}
  - {name: RH, joints: [RH_HAA, RH_HFE, RH_KFE], foot: RH_FOOT}
# Standing posture, per leg HAA, HFE, KFE, in leg order (rad).
default_joint_positions: [-0.25,  0.60, -0.85,
                           0.25,  0.60, -0.85,
                          -0.25, -0.60,  0.85,
                           0.25, -0.60,  0.85]
nominal_base_height: 0.575         # m, base origin above flat ground when standing
