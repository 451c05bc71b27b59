# Indoors out and back, about 70 m: down a corridor, round its corner on a bend, slowly through a
# doorway into a carpeted room, across it on a bend, a wait, a turn on the spot and the same way
# back. Corners and doorways as a rider takes them, unlike corridor_loop's turns on the spot.
name: corridor_doorways
environment: indoor
cruise_speed_mps: 1.1
turn_rate_dps: 40
segments:
  - {pause_s: 3.0}
  - {forward_m: 8.0}
  - {arc_m: 2.356194, turn_deg: 90}                 # the corridor's corner, 1.5 m radius
  - {forward_m: 6.0}
  - {forward_m: 1.0, speed_mps: 0.4}                # a doorway
  - {forward_m: 3.0, surface: carpet}
  - {arc_m: 4.712389, turn_deg: -90, surface: carpet}   # across the room, 3 m radius
  - {forward_m: 4.0, surface: carpet}
  - {pause_s: 2.0}
  - {turn_deg: 180, surface: carpet}
  - {forward_m: 4.0, surface: carpet}
  - {arc_m: 4.712389, turn_deg: 90, surface: carpet}
  - {forward_m: 3.0, surface: carpet}
  - {forward_m: 1.0, speed_mps: 0.4}
  - {forward_m: 6.0}
  - {arc_m: 2.356194, turn_deg: -90}
  - {forward_m: 8.0}
  - {pause_s: 2.0}
  - {turn_deg: 180}
