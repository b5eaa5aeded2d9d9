"""Chapter 5: the sliding-mode example, the VGA and Comau case studies of the switched ISM
controller, the velocity-profile and ADRC comparisons, and the sensitivity study."""
