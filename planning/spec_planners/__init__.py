"""The spec planners: one per kind of task spec, behind one online contract (a spec and a state in, an active task out)."""
