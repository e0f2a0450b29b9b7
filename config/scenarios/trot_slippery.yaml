# Trot on a slippery floor (friction 0.25, wet tiles) with a step to 1.0 m/s, the MPC told the
# floor's friction (its friction cone otherwise assumes task.yaml's 0.5). Measured: before the
# MPC's external-force estimate the same run fell at 4.55 s without mpc.friction_coefficient;
# with the estimate it holds either way, and at friction 0.2 it falls either way.
# Acceptance: no fall, mean vx within 10 % of 1.0 m/s.
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 4.0, gait: trot, vx: 1.0}
floor_friction: 0.25
mpc: {friction_coefficient: 0.25}
