# One node of a task scene graph. Node 0 is the origin marker.
uint32 index
string description                 # the sentence said with this object (empty for node 0)
string object_type                 # concept of the demonstrated (or chosen) object
string[] concepts                  # concepts the node must satisfy (goal graphs)
bool changed                       # goal graphs: the request changes this node
uint32 reference                   # index of the node this one is placed relative to
string relation                    # top, bottom, left, right, top right, top left, bottom right, bottom left
geometry_msgs/Point position       # centre in the robot base frame
Footprint footprint
