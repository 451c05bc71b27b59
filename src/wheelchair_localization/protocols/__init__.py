"""Device protocols: bytes in, records out. No rospy here."""
