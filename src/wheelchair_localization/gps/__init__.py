"""GPS fixes with honest uncertainty. No rospy here."""
