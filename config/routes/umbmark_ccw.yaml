# UMBmark: the same 4 m square counter-clockwise.
name: umbmark_ccw
environment: indoor
cruise_speed_mps: 0.6
turn_rate_dps: 30
segments:
  - {forward_m: 4.0}
  - {turn_deg: 90}
  - {forward_m: 4.0}
  - {turn_deg: 90}
  - {forward_m: 4.0}
  - {turn_deg: 90}
  - {forward_m: 4.0}
  - {turn_deg: 90}
