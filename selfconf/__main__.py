import sys

from selfconf.cli import main

sys.exit(main())
