"""Chapter 2: the trajectory-planning examples (cubic, quintic, trapezoidal velocity profile)."""
