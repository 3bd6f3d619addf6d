"""language of Hi-Viscont."""
