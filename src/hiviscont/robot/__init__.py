"""robot of Hi-Viscont."""
