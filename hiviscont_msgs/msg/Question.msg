# A question the task node asks the person (/task/question); the answer is the next sentence on
# /utterance. Kinds: which (which object for a node), change (does the request change a node),
# teach (describe an object the robot was never taught).
std_msgs/Header header
uint32 id                          # increases with every question; a re-phrasing keeps the id
uint32 attempt                     # 1 when first asked, 2.. for each re-phrasing
string kind
string text                        # the question, for a person
uint32 node_index                  # the scene-graph node it is about (0: none)
Detection[] candidates             # objects offered (kind which), in the order the text names them; images left empty
string[] choices                   # how the text names each candidate, e.g. "the green curve block on the left"
string[] answers                   # what the robot understands besides a choice, e.g. "any of them", "skip it", "stop"
builtin_interfaces/Time deadline   # without an answer by then the robot goes on as without dialogue, saying why
