"""Fixtures of the control tests; helpers shared by several modules are in
tests/adaptive_cases.py."""

from __future__ import annotations

import pytest

from impedance.control.adaptive.gains import AdaptiveGains


@pytest.fixture(scope="session")
def paper_gains() -> AdaptiveGains:
    """The gains of the paper's Section 5 (read-only, so shared)."""
    return AdaptiveGains.paper()
