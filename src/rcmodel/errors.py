"""The package's two kinds of "no answer": bad input (an error) and a model outcome (a result).

:class:`InputError` is for bad input only: a value in an athlete file, a parameter set or a
command-line option outside its allowed range, a missing file, an unknown name. Its message is one
line naming the file or option, the field, the value and the allowed range; the command line prints
it and exits with status 2. Programming errors stay ``ValueError``/``TypeError``.

:data:`REASONS` holds the model outcomes: a valid seat where the hand cannot hold the rim, or where
the push cannot beat the resistance, is an answer of the model, not an error. Both race models
return it as a reason code next to their numbers (``""`` when there is a number), never NaN.
This module imports nothing from the package, so that every layer may use it.
"""

from __future__ import annotations


class InputError(ValueError):
    """A bad value in an athlete file, a parameter set or a command-line option (one line)."""


#: Reason codes of the race models and their one-line meaning ('' = a result was found).
REASONS = {
    "": "ok",
    "no_reach": "the hand cannot hold the rim at any alpha",
    "too_weak": "the push from rest cannot overcome rolling resistance",
    "stalled": "the chair stops: a push cycle gives less than the resistance takes",
}


def reason_message(reason: str) -> str:
    """The one-line meaning of a reason code of :data:`REASONS`."""
    return REASONS[str(reason)]


def one_line(text: object, limit: int = 300) -> str:
    """The first non-empty line of a message, ANSI colours removed, cut to ``limit`` characters.

    Used wherever an error from somewhere else (a traceback, a kernel, a worker) becomes one line
    of the command line's output.
    """
    import re

    text = re.sub(r"\x1b\[[0-9;]*[A-Za-z]", "", str(text))
    lines = [ln.strip() for ln in text.strip().splitlines() if ln.strip()]
    line = lines[0] if lines else ""
    return line if len(line) <= limit else line[: limit - 1] + "…"
