"""csgc.control layer (see DESIGN.md)."""
