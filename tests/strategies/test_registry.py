"""The strategy registry: refuses duplicates, lists what it holds, resolves phases."""

import pytest

from csgc.strategies import REGISTRY, ManipulationStrategy, PhasePattern, StrategyRegistry
from csgc.strategies.base import StrategyNotImplemented
from csgc.strategies.registry import StrategyRegistryError

FAMILIES = {"reach", "grasp", "push", "lift", "pivot", "release"}


def _strategy(name, *patterns, outcomes=("done",)):
    return type(name.title(), (ManipulationStrategy,), {
        "name": name, "serves": tuple(patterns), "outcomes": frozenset(outcomes)})


def test_builtin_registry_covers_every_family():
    assert {cls.family for cls in REGISTRY} == FAMILIES
    assert REGISTRY.names() == sorted(REGISTRY.names())


def test_duplicate_name_is_refused():
    reg = StrategyRegistry()
    reg.add(_strategy("a", PhasePattern("co-manip")))
    with pytest.raises(StrategyRegistryError, match="already registered"):
        reg.add(_strategy("a", PhasePattern("co-manip")))


def test_declaration_without_phases_or_outcomes_is_refused():
    reg = StrategyRegistry()
    with pytest.raises(StrategyRegistryError, match="serves no phase"):
        reg.add(_strategy("a"))
    with pytest.raises(StrategyRegistryError, match="declares no outcome"):
        reg.add(_strategy("b", PhasePattern("co-manip"), outcomes=()))


def test_unknown_name_lists_alternatives():
    with pytest.raises(StrategyRegistryError, match=r"did you mean 'carry'\?.*known: "):
        REGISTRY.get("cary")


def test_most_specific_pattern_wins_and_ties_are_errors():
    reg = StrategyRegistry()
    reg.add(_strategy("generic", PhasePattern("dbl-f-manip")))
    reg.add(_strategy("pushing", PhasePattern("dbl-f-manip", primitive="push-pull")))
    phase = {"name": "dbl-f-manip", "key": "dbl-f-manip", "primitive": "push-pull"}
    assert reg.resolve(phase).name == "pushing"
    assert reg.resolve({**phase, "primitive": "lift-up"}).name == "generic"
    reg.add(_strategy("other", PhasePattern("dbl-f-manip", primitive="push-pull")))
    with pytest.raises(StrategyRegistryError, match="equally well"):
        reg.resolve(phase)
    with pytest.raises(StrategyRegistryError, match="no strategy serves"):
        reg.resolve({"name": "x", "key": "co-manip"})


def test_sep_manip_roles_bind_reach_and_retreat():
    base = {"key": "sep-manip", "primitive": "push-pull"}
    assert REGISTRY.resolve({**base, "name": "sep1-manip", "role": "reach"}).name == "reach"
    assert REGISTRY.resolve({**base, "name": "sep2-manip", "role": "release"}).name == "retreat"


def test_declared_only_strategies_say_so_when_run():
    cls = _strategy("sketch", PhasePattern("co-manip"))
    assert cls.implemented is False
    with pytest.raises(StrategyNotImplemented, match="declared"):
        cls().tick(None)


def test_every_builtin_strategy_has_a_behaviour():
    missing = [cls.name for cls in REGISTRY if not cls.implemented]
    assert missing == [], f"declared but not implemented: {missing}"
