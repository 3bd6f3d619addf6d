"""Minimal ros2 command line for wheel-based ROS 2 installs."""
