"""discretization layer."""
