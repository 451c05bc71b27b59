"""The chair without the chair: device emulators and (later) the simulator."""
