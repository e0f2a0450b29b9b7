# Trot forward at 0.5 m/s (acceptance: no fall, mean vx within 10 % of 0.5 m/s, |vy| < 0.1 m/s).
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, vx: 0.5}
