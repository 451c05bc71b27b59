# Every kind of fault the simulator can inject, once, over the outdoor quad (127 s):
# `roslaunch wheelchair_localization outdoor.launch sim:=true faults:=all_kinds`. Times are seconds of
# the route: a 3 s pause, then the sides at cruise speed about 6-33 s, 42-59 s (brick), 68-95 s (under
# trees) and 104-121 s (brick), turns between. See src/wheelchair_localization/sim/faults.py.
faults:
  - {at_s: 12.0, kind: garbage, device: imu, bytes: 400}       # line noise in the ANPP stream
  - {at_s: 18.0, kind: unplug, device: imu, for_s: 3.0}        # Orientus cable out: no gyro, no compass
  - {at_s: 24.0, kind: unplug, device: encoders, for_s: 2.0}   # Galileo's USB out; it keeps counting
  - {at_s: 30.0, kind: garbage, device: gps, bytes: 200}       # in the NMEA stream
  - {at_s: 46.0, kind: encoder_reboot, for_s: 0.5}             # the sketch resets: counts from zero
  - {at_s: 50.0, kind: imu_over_range, for_s: 1.5}             # a kerb on the brick paving
  - {at_s: 54.0, kind: garbage, device: encoders, bytes: 300}  # in the Galileo frames
  - {at_s: 58.0, kind: gps_cold_start, for_s: 30.0}            # no fix for 30 s
  - {at_s: 90.0, kind: unplug, device: gps, for_s: 3.0}        # the BU-353 pulled out
  - {at_s: 110.0, kind: clock_jump_back, by_s: 5.0}            # the simulated clock jumps back
