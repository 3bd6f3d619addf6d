# One stored version of a concept memory.
uint32 version
string change                      # what made it, e.g. "learned green_curve_block", "forgot x", "reverted to 3"
string saved_at                    # ISO 8601 UTC time of the save ("" for versions saved before histories)
uint32 concept_count
bool current                       # the version the server holds now
