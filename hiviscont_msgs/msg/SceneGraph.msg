std_msgs/Header header
string kind                        # "demonstration" or "goal"
string request                     # the request a goal graph was inferred from
SceneGraphNode[] nodes
