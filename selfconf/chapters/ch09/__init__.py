"""Chapter 9: end-to-end collision avoidance with NAF (Cases 1-4, the random initial configuration),
the test simulations, and the ablation of why the agent collides."""
