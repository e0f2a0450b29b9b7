# Gait templates of the reference ANYmal C example (shared/reference/ocs2_defaults.md).
# A mode is the set of feet IN CONTACT, in leg order LF, RF, LH, RH joined by '_';
# STANCE = all four, FLY = none. Mode k is active on [switching_times[k], switching_times[k+1])
# of one cycle; the times start at 0 and the cycle duration is the last time (s).
# Read by loadGaitLibrary (include/legged_nmpc/ocp/gait/gait.h); every key is required.
gaits:
  stance:
    modes: [STANCE]
    switching_times: [0.0, 0.5]
  trot:
    modes: [LF_RH, RF_LH]
    switching_times: [0.0, 0.35, 0.70]
  standing_trot:
    modes: [LF_RH, STANCE, RF_LH, STANCE]
    switching_times: [0.00, 0.30, 0.35, 0.65, 0.70]
  flying_trot:
    modes: [LF_RH, FLY, RF_LH, FLY]
    switching_times: [0.00, 0.27, 0.30, 0.57, 0.60]
  pace:
    modes: [LF_LH, FLY, RF_RH, FLY]
    switching_times: [0.0, 0.28, 0.30, 0.58, 0.60]
  standing_pace:
    modes: [LF_LH, STANCE, RF_RH, STANCE]
    switching_times: [0.0, 0.30, 0.35, 0.65, 0.70]
  dynamic_walk:
    modes: [LF_RF_RH, RF_RH, RF_LH_RH, LF_RF_LH, LF_LH, LF_LH_RH]
    switching_times: [0.0, 0.2, 0.3, 0.5, 0.7, 0.8, 1.0]
  static_walk:
    modes: [LF_RF_RH, RF_LH_RH, LF_RF_LH, LF_LH_RH]
    switching_times: [0.0, 0.3, 0.6, 0.9, 1.2]
  amble:
    modes: [RF_LH, LF_LH, LF_RH, RF_RH]
    switching_times: [0.0, 0.15, 0.40, 0.55, 0.80]
  lindyhop:
    modes: [LF_RH, STANCE, RF_LH, STANCE, LF_LH, RF_RH, LF_LH, STANCE, RF_RH, LF_LH, RF_RH, STANCE]
    switching_times: [0.00, 0.35, 0.45, 0.80, 0.90, 1.125, 1.35, 1.70, 1.80, 2.025, 2.25, 2.60,
                      2.70]
  skipping:
    modes: [LF_RH, FLY, LF_RH, FLY, RF_LH, FLY, RF_LH, FLY]
    switching_times: [0.00, 0.27, 0.30, 0.57, 0.60, 0.87, 0.90, 1.17, 1.20]
  pawup:
    modes: [RF_LH_RH]
    switching_times: [0.0, 2.0]
