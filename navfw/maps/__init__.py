"""Readers for map files and built-in map data (images, MR.CLAM landmarks)."""
