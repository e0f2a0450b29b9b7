# A 100 N, 0.2 s lateral push on the base while trotting in place (acceptance: survives).
duration: 12.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
pushes:
  - {t: 5.0, duration: 0.2, force: [0.0, 100.0, 0.0]}
