"""python -m gait_tools.gait_search: the gait_search command line."""
import sys

from gait_tools.gait_search.cli import main

sys.exit(main())
