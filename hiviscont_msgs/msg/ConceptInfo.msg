# A concept held by a concept server and its relations to other concepts.
string name
string kind                        # "leaf" or "non_leaf"
string concept_type                # e.g. object, color, affordance, or a hierarchy level
string[] relation_types            # parallel to related_concepts: has_color, has_affordance, is_a
string[] related_concepts
bool taught_in_session             # true for concepts taught after the memory was trained
