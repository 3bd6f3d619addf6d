"""concepts of Hi-Viscont."""
