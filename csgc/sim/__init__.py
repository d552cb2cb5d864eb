"""csgc.sim layer (see docs/architecture.md and docs/sim-model.md)."""
