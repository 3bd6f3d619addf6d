"""Reliability benchmark of the running graph (the harness is ROS glue: hiviscont_tasks.reliability_bench)."""
