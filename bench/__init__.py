"""Runners over stations: the episode runner, soak, paced rate tests and every benchmark that simulates."""
