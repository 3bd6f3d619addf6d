"""domains of Hi-Viscont."""
