"""Robots (Turtlebot, Baxter, Movo): models built into a MultibodyPlant, their drivers and skills."""
