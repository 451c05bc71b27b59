"""Thin rospy nodes around the protocol cores, and the serial link they share."""
