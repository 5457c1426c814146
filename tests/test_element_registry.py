"""The element-kind registry (`ridelab.elements`): every kind's keys are declared file keys
with their documentation, and every kind acts through a mount the builder makes."""

from __future__ import annotations

from pathlib import Path

import pytest

from ridelab.elements import CURVE_KINDS, MOUNTS, kinds_of, lift_off
from ridelab.params.schema import SuspensionParams, TireParams

CONVENTIONS = (Path(__file__).resolve().parents[1] / "docs" / "conventions.md").read_text()


@pytest.mark.parametrize("kind", CURVE_KINDS, ids=lambda k: k.name)
def test_a_kinds_keys_are_declared_and_documented(kind):
    assert kind.keys, kind.name
    for key in kind.keys:
        assert key in SuspensionParams.model_fields, key
        assert f"`{key}" in CONVENTIONS, key
    assert kind.mount in MOUNTS
    assert kind in kinds_of(kind.mount)


def test_lift_off_and_the_mounts():
    assert MOUNTS[0] == lift_off.MOUNT
    assert all(key in TireParams.model_fields for key in lift_off.KEYS)
    # the names the results report (`details.equivalent`) are unique
    assert len({k.name for k in CURVE_KINDS}) == len(CURVE_KINDS)
