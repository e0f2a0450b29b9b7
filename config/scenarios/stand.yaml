# Standing still for 10 s (issue 5 acceptance: no fall, base height within 2 cm of nominal,
# horizontal drift < 5 cm).
duration: 10.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
