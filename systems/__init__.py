"""Drake Systems: sensors, state projection, the planner LeafSystem, controllers, scenarios, Meshcat helpers."""
