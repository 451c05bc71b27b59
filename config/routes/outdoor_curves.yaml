# A closed loop of curved paths outdoors, about 270 m: bends, an S-bend and a figure eight driven
# through without stopping (the chair slows for each bend's radius), a 1:12 ramp up and one down,
# a footpath's 2% cross-slope, a turn on the spot at a kerb, part on brick and part under trees.
# The heading changes all the time, as on a campus path, unlike the quad's straight legs and turns
# on the spot. Lengths to 1 um so the loop closes (the two ramps' horizontal shortening cancels).
name: outdoor_curves
environment: outdoor
origin: {latitude_deg: -27.4975, longitude_deg: 153.0137, altitude_m: 20.0}
cruise_speed_mps: 1.4
turn_rate_dps: 40
segments:
  - {pause_s: 3.0}
  - {forward_m: 6.0}                                    # east
  - {forward_m: 12.0, grade_pct: 8.333333}              # up a 1:12 ramp
  - {forward_m: 7.0}
  - {arc_m: 15.707963, turn_deg: 90}                    # a 10 m radius bend to the north
  - {arc_m: 4.712389, turn_deg: -45, surface: brick}    # an S-bend on a 6 m radius
  - {arc_m: 4.712389, turn_deg: 45, surface: brick}
  - {forward_m: 28.0, gps: obstructed, cross_slope_pct: 2.0}
  - {forward_m: 2.0, gps: obstructed}
  - {pause_s: 1.0}                                      # a kerb
  - {turn_deg: 90}                                      # on the spot, to the west
  - {forward_m: 15.0}
  - {arc_m: 31.415927, turn_deg: 360}                   # a figure eight of 5 m radius
  - {arc_m: 31.415927, turn_deg: -360}
  - {forward_m: 14.0}                                   # west
  - {forward_m: 12.0, grade_pct: -8.333333}             # down a 1:12 ramp
  - {forward_m: 14.0}
  - {arc_m: 15.707963, turn_deg: 90}                    # to the south
  - {forward_m: 23.485281, surface: brick}
  - {arc_m: 23.561945, turn_deg: 90, gps: obstructed}   # a 15 m radius bend under trees, to the east
  - {forward_m: 11.485281}
  - {pause_s: 1.0}
