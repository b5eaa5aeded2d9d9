"""Chapter 13: the Epson VT6: its NAF agent, replay through the controller interface, and the
fidelity of the real robot's recording against the virtual one."""
