"""The bundled demos: scenario files shipped in ``sloshpin/data/`` (copies in ``demos/``).

``sloshpin demo NAME`` runs exactly what ``sloshpin run <that file>`` runs; a demo is its
file and nothing else, so users can copy it and change it.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from .errors import InputError


def _folder() -> Path:
    # the package data folder; a real folder for installed and editable packages alike
    return Path(str(resources.files("sloshpin") / "data"))


def demo_names() -> list[str]:
    """Names of the bundled demos, sorted."""
    return sorted(p.stem for p in _folder().glob("*.toml"))


def demo_path(name: str) -> Path:
    """The scenario file of demo ``name``.

    Raises:
        InputError: there is no demo of that name (the message lists the demos).
    """
    path = _folder() / f"{name}.toml"
    if not path.is_file():
        raise InputError(f"unknown demo {name!r}; available demos: {', '.join(demo_names())}")
    return path


def demo_description(name: str) -> str:
    """The first comment line of the demo's file: what it shows."""
    with open(demo_path(name), encoding="utf-8") as f:
        for line in f:
            if line.startswith("#"):
                return line.lstrip("#").strip()
    return ""
