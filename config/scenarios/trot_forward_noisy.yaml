# trot_forward with the seeded sensor noise of the simulator on (SimNoiseSettings defaults:
# IMU orientation 0.002 rad, gyro 0.005 rad/s, accelerometer 0.05 m/s^2, encoders 0.0005 rad and
# 0.01 rad/s per 1 kHz sample). Acceptance: the same bars as trot_forward (no fall, mean vx
# within 10 % of 0.5 m/s, |vy| < 0.1 m/s).
duration: 12.0
seed: 1
sensor_noise: true
commands:
  - {t: 0.0, gait: stance}
  - {t: 1.0, gait: trot}
  - {t: 2.0, gait: trot, vx: 0.5}
