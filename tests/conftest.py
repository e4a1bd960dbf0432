"""Shared settings of the validation tests.

The test modules import the linear-theory oracle as ``import linear_theory``; this file puts
``tests/`` on the import path so that works however pytest is started.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

#: gravity of the paper's cases (PHYSICS.md), m/s^2
G = 9.8


@pytest.fixture(scope="session")
def gravity() -> float:
    return G
