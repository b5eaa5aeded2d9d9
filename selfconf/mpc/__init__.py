"""Model predictive control baselines (Sec 12.4: the MPC of the UR5 teleoperation scene)."""
