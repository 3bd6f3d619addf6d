"""study of Hi-Viscont."""
