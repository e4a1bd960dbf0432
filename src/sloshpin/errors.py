"""The exceptions sloshpin raises on purpose.

Everything else that escapes sloshpin is a programming error (sloshpin's or the caller's) and
is never reported as a physical breakdown. The command line maps :class:`InputError` to exit
status 2 and :class:`Breakdown` to exit status 1.
"""

from __future__ import annotations

import math


class SloshpinError(Exception):
    """Base class of the errors sloshpin raises on purpose."""


class InputError(SloshpinError, ValueError):
    """Bad input: the message names the file (where there is one), the key and what it allows."""


class Breakdown(SloshpinError):
    """A run that cannot go on: the liquid left the model's range, or the state blew up.

    Attributes:
        t: simulated time at which the run broke down, s.
        reason: why, in words a user can act on.
    """

    def __init__(self, t: float, reason: str):
        self.t = float(t)
        self.reason = str(reason)
        super().__init__(self.message)

    @property
    def message(self) -> str:
        """``t = ... s: reason``."""
        when = f"{self.t:.4f}" if math.isfinite(self.t) else str(self.t)
        return f"t = {when} s: {self.reason}"
