"""Segments and localises objects on a mono-coloured table from RGB-D camera views."""
