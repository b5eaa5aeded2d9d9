"""Chapter 11: joint-space planning with OMPL's SBL, its time law, the hybrid dual-mode controller of
Algorithm 3, the Artificial Potential Fields baseline, and the evaluation protocol of Sec 11.4."""
