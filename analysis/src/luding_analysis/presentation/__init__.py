"""Figures, tables and reports made from the physics."""
