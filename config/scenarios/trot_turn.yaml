# Trot turning on the spot at 0.5 rad/s (acceptance: no fall, mean yaw rate within 15 %).
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, wz: 0.5}
