"""tasks of Hi-Viscont."""
