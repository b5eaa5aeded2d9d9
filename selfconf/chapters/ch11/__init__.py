"""Chapter 11: the hybrid SBL planner + DRL controller: scenarios, the protocol of Sec 11.4, spot
welding and the APF comparison, and the planning-time study."""
