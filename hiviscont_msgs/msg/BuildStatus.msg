# Progress of a build, published once per state change of a node.
std_msgs/Header header
string state                       # idle, demonstrating, planning, building, asking, succeeded, failed, cancelled, refused
uint32 node_index                  # node being built (0 when not building)
uint32 node_count
string[] concepts                  # concepts the current node must satisfy
string chosen_object               # detection or object chosen for it
uint32 attempts
string message                     # what happened, for a person
