"""A Bayesian searcher: a belief over the source's position on the robot's own map, and moves
chosen for the information they are expected to bring per metre (infotaxis)."""
