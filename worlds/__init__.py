"""Worlds as their own layer: one module per world kind (Cleanup rooms, corridors, the table), the scenario and its schema."""
