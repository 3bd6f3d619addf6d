"""Concept server: teach, classify, query and list concepts of a FALCON or Hi-Viscont concept memory."""
