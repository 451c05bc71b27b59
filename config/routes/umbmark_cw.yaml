# UMBmark (Borenstein & Feng): a 4 m square driven clockwise, stopping for each
# 90 degree turn on the spot. Start at the world origin facing +x (east).
name: umbmark_cw
environment: indoor
cruise_speed_mps: 0.6
turn_rate_dps: 30
segments:
  - {forward_m: 4.0}
  - {turn_deg: -90}
  - {forward_m: 4.0}
  - {turn_deg: -90}
  - {forward_m: 4.0}
  - {turn_deg: -90}
  - {forward_m: 4.0}
  - {turn_deg: -90}
