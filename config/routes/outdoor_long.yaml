# A long outdoor route (about 1.2 km: two laps of a 600 m block) where
# dead-reckoning drift dominates and the GPS must earn its keep.
name: outdoor_long
environment: outdoor
origin: {latitude_deg: -27.4975, longitude_deg: 153.0137, altitude_m: 20.0}
cruise_speed_mps: 1.8
turn_rate_dps: 40
repeat: 2
segments:
  - {pause_s: 3.0}
  - {forward_m: 180.0}
  - {turn_deg: 90}
  - {forward_m: 120.0, surface: brick}
  - {turn_deg: 90}
  - {forward_m: 180.0, gps: obstructed}
  - {turn_deg: 90}
  - {forward_m: 120.0}
  - {turn_deg: 90}
