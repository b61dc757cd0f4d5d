"""Learning environments on troupe's in-process engine (docs/PYTHON.md, "Environments").

foraging_v0: the study's task for the whole team, a PettingZoo Parallel environment.
single_robot_v0: one robot of it, a Gymnasium environment, the rest of the team troupe's controllers.
batch: many trials of one world stepped together on a pool of threads, as arrays.
"""
