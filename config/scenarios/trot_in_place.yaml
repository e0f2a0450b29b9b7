# Trot in place for 20 s (acceptance: no fall, horizontal drift < 0.3 m).
duration: 20.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
