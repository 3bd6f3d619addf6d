"""Simulated Franka FR3 (MuJoCo, mink differential IK): cameras, joint states, pick-and-place and simulator services."""
