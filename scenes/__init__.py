"""The MJCF scenes and their generated textures, installed as package data of `rigbench.scenes` (no code)."""
