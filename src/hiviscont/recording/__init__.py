"""Runs recorded as ROS 2 bags (MCAP, the format rosbag2 reads and writes by default).

``hiviscont.recording.bag`` holds what needs no ROS: message definitions from the installed .msg
files, writing serialized messages, and a recording's summary. The recorder and the player are
ROS glue in ``hiviscont_tasks.bag``; ``hiviscont bag info|play|record`` reaches them from here.
"""
