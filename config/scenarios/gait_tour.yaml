# Every gait in turn, in place, 4 s each (acceptance: no fall through every switch). Switches
# happen at the first cycle boundary of the running gait at or after the request + the
# gait_switch_lead_time of mpc.yaml (0.3 s; gait_schedule.h).
duration: 38.0
seed: 1
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 5.0, gait: standing_trot}
  - {t: 9.0, gait: static_walk}
  - {t: 13.0, gait: dynamic_walk}
  - {t: 17.0, gait: pace}
  - {t: 21.0, gait: flying_trot}
  - {t: 25.0, gait: trot}
  - {t: 29.0, gait: stance}
