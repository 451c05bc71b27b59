"""Motion from wheel counts. No rospy here."""
