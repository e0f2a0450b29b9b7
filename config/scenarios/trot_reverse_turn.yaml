# Full-speed reversal of the forward velocity and the yaw rate together (1 m/s, 1 rad/s ->
# -1 m/s, -1 rad/s) while trotting. Acceptance: no fall. With the command as a step (no
# mpc.yaml command_acceleration) the trot fell 0.56 s after the reversal: stance feet lost
# contact, then the body touched the floor.
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, vx: 1.0, wz: 1.0}
  - {t: 6.0, gait: trot, vx: -1.0, wz: -1.0}
