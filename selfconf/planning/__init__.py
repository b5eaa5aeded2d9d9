"""Joint-space planning (Chapter 11's tools): the planning model, OMPL's SBL and its time law, the
hybrid dual-mode controller of Algorithm 3, and the Artificial Potential Fields baseline."""
