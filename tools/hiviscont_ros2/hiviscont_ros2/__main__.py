"""`python -m hiviscont_ros2 ...`: the project's `ros2` command (scripts/bin/ros2)."""

import sys

from hiviscont_ros2.cli import main

sys.exit(main())
