"""`python -m hiviscont_ros2 ...`: the project's `ros2` command (scripts/bin/ros2)."""

import os
import sys

from hiviscont_ros2.cli import main

status = main()
# The verb's work and output are done: leave without the interpreter's finalisation, where a
# middleware thread that never joins would hold the process (its teardown was bounded already).
sys.stdout.flush()
sys.stderr.flush()
os._exit(status if isinstance(status, int) else 1)
