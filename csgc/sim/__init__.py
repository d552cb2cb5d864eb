"""csgc.sim layer (see DESIGN.md)."""
