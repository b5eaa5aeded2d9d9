"""The thesis chapters, one package each, on top of the core library (robots, dm_control tasks, NAF
and its runner, controllers, planners, MPC, the controller emulator, bag I/O, report helpers).

A chapter package holds what is that chapter's alone: its run specifications (``specs.py``), its
experiments and evaluation, the summary that turns result arrays into ``metrics/chN.json``
(``summary.py``), its figures (``figures.py``) and the verdicts of its claims (``verdicts.py``).
The core never imports a chapter; a chapter imports another only through that chapter's public
names (Chapter 10 builds on Chapter 9's ``specs.run_spec``). ``selfconf.thesis_tables`` assembles
every chapter's tables. docs/architecture.md draws the layers.
"""
