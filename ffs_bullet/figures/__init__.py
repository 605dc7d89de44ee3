"""Figures: pictures of trials and worlds (trajectory plots, search snapshots, layers, beliefs, animations)."""
