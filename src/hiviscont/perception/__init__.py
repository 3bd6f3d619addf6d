"""perception of Hi-Viscont."""
