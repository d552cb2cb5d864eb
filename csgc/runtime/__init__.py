"""csgc.runtime layer (see DESIGN.md)."""
