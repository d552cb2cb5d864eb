"""csgc.graph layer (see DESIGN.md)."""
