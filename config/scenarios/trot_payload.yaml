# Trot at 0.5 m/s carrying 15 kg (29 % of the robot's 52 kg) the MPC does not know about: its
# external-force estimate (mpc.yaml external_force_estimate) takes the extra weight in within
# ~0.2 s. Without the estimate this run fell at 4.0 s.
# Acceptance: no fall, mean vx within 10 % of 0.5 m/s, base never more than 5 cm below nominal.
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, vx: 0.5}
model_mismatch: {base_mass_add: 15.0}
