# Around a quad: about 150 m, partly on brick paving (where the real chair's IMU
# dropped out from vibration), with a stretch under trees where the GPS is poor.
# The origin is where the loop starts (any point on Earth works).
name: outdoor_quad
environment: outdoor
origin: {latitude_deg: -27.4975, longitude_deg: 153.0137, altitude_m: 20.0}
cruise_speed_mps: 1.5
turn_rate_dps: 40
segments:
  - {pause_s: 3.0}
  - {forward_m: 45.0}
  - {turn_deg: 90}
  - {forward_m: 30.0, surface: brick}
  - {turn_deg: 90}
  - {forward_m: 45.0, gps: obstructed}
  - {turn_deg: 90}
  - {forward_m: 30.0, surface: brick}
  - {turn_deg: 90}
