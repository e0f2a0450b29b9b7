# Full-speed reversal of all three command components together (1 m/s, 0.5 m/s, 1 rad/s ->
# -1 m/s, -0.5 m/s, -1 rad/s) while trotting. Acceptance: no fall. With the command as a step
# (no mpc.yaml command_acceleration) the trot fell 0.59 s after the reversal.
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, vx: 1.0, vy: 0.5, wz: 1.0}
  - {t: 6.0, gait: trot, vx: -1.0, vy: -0.5, wz: -1.0}
