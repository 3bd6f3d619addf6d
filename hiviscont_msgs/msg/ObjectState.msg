# An object in the simulator: its instance name, its type (a domain leaf) and its pose.
string name
string object_type
geometry_msgs/Pose pose
