"""Hi-Viscont core library: concept learning, task scene graphs, perception and robot skills.

Nothing in this package imports ROS; the ROS 2 packages at the repository root are thin wrappers.
"""

__version__ = "0.1.0"
