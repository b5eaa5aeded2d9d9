"""Chapter 12: the teleoperated UR5 (operator data, bags, rewards, training, experiments)."""
