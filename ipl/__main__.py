import sys

from ipl.cli import main

sys.exit(main())
