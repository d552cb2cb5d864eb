"""csgc.spec layer (see DESIGN.md)."""
