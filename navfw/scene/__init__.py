"""Exact 2-D scene geometry: shapes, scene files, terrain regions, polygon contact."""
