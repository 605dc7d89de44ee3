"""Figures: floor plans, trajectories, map layers and animations (matplotlib, headless)."""
