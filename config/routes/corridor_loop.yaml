# The thesis' indoor run: down a corridor, right, along, left, along, turn on
# the spot and the same way back to the start (about 2 x 31 m). The rider waits
# a moment before setting off and after turning round.
name: corridor_loop
environment: indoor
cruise_speed_mps: 1.1
turn_rate_dps: 40
segments:
  - {pause_s: 3.0}
  - {forward_m: 12.0}
  - {turn_deg: -90}
  - {forward_m: 7.0}
  - {turn_deg: 90}
  - {forward_m: 12.0}
  - {turn_deg: 180}
  - {pause_s: 2.0}
  - {forward_m: 12.0}
  - {turn_deg: -90}
  - {forward_m: 7.0}
  - {turn_deg: 90}
  - {forward_m: 12.0}
  - {turn_deg: 180}
