"""Fixtures of the benches and tests: seeded closed-loop scenarios and their worlds.

Not part of the runtime: nothing in ``csgc`` outside this package imports it. The benches
(``bench/*.py``) and the tests build their scenarios from here.
"""

from csgc.benchkit.payload_world import build_payload_world
from csgc.benchkit.probe_tumble import tumble_with_probes
from csgc.benchkit.walk import path_error, walk_scenario

__all__ = ["build_payload_world", "path_error", "tumble_with_probes", "walk_scenario"]
