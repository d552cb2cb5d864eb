"""csgc.strategies layer (see DESIGN.md)."""
