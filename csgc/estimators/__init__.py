"""csgc.estimators layer (see DESIGN.md)."""
