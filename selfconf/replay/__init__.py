"""Controller-interface emulator of Chapter 13: a stand-in for Epson RC+ and the RC700 controller.

The thesis (Sec. 13.1-13.2.1) streams the virtual robot's joint configuration as a string over
TCP/IP to an Epson RC+ program, which decodes it and runs SPEL+ motion commands (Appendix B) on
the Epson VT6. This package emulates that side: :mod:`~selfconf.replay.spel` parses a SPEL+-style
command subset, :mod:`~selfconf.replay.motion` executes it on an emulated VT6 (trapezoidal velocity
profiles, continuous path, Table 13.1 limits), :mod:`~selfconf.replay.server` serves it over TCP and
:mod:`~selfconf.replay.client` is a small synchronous client.
"""
