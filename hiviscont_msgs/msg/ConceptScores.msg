# Probabilities that one detection is each of the listed concepts.
string detection_id
string[] concepts
float32[] probabilities
