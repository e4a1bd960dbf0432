"""Shared settings of the validation tests.

The test modules import the linear-theory oracle as ``import linear_theory``; this file puts
``tests/`` on the import path so that works however pytest is started.

It also checks that every ``sloshpin.*`` module the tests imported comes from the same
package folder as ``sloshpin`` itself: with another copy of sloshpin installed in editable
mode, a module name that no longer exists here (``sloshpin.scenario``, say) would otherwise
be imported silently from that copy.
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


def _foreign_sloshpin_modules() -> list[str]:
    """sloshpin.* modules loaded from outside the folder of the sloshpin package."""
    import sloshpin

    home = Path(sloshpin.__file__).resolve().parent
    out = []
    for name, module in list(sys.modules.items()):
        if not name.startswith("sloshpin."):
            continue
        file = getattr(module, "__file__", None)
        if file is not None and not Path(file).resolve().is_relative_to(home):
            out.append(f"{name} from {file}")
    return out


@pytest.fixture(scope="session", autouse=True)
def _one_sloshpin():
    yield
    foreign = _foreign_sloshpin_modules()
    assert not foreign, ("modules of another sloshpin copy were imported (a stale module "
                         "name?): " + "; ".join(foreign))
