"""Task node: scene graph from a demonstration, goal graph from a request, and the build loop."""
