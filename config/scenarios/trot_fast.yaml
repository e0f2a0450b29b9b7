# Trot at 1.0 m/s, the forward command limit (acceptance: no fall, mean vx >= 0.85 m/s).
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, vx: 1.0}
