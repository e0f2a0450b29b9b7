# Trot sideways at 0.3 m/s (acceptance: no fall, mean vy within 15 % of 0.3 m/s).
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, vy: 0.3}
