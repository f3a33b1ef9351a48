"""The MJCF robots, installed as package data of `rigbench.robots` (no code)."""
