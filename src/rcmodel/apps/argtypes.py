"""argparse value types of the command line: one clear line naming the option, the value and the
allowed range for any bad value (:mod:`rcmodel.apps.cli`)."""

from __future__ import annotations

import argparse
import math

from rcmodel.errors import InputError
from rcmodel.inputs.safeyaml import show


def number(name, lo, hi, unit, *, position=False):
    """argparse type: a finite float within [lo, hi], with a one-line message naming the option;
    a ``position`` [mm] is 0 or at least 1 mm from it (0.33 is metres, as in an athlete file)."""
    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {show(text)}: not a number") from None
        if not (math.isfinite(v) and lo <= v <= hi):
            raise argparse.ArgumentTypeError(
                f"{name} = {show(text)[1:-1]}: allowed range {lo:g} to {hi:g} {unit}".rstrip())
        if position and 0 < abs(v) < 1:
            raise argparse.ArgumentTypeError(
                f"{name} = {show(text)[1:-1]}: the unit is mm; a value below 1 looks like metres")
        return v
    return parse


def count(name, lo, hi):
    """argparse type: a whole number within [lo, hi], with a one-line message naming the option."""
    def parse(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {show(text)}: not a whole number") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{name} = {v}: allowed range {lo} to {hi}")
        return v
    return parse


def model(allowed):
    """argparse type of ``--model``: a family of :mod:`rcmodel.studies.families` (or ``both``);
    the deprecated ``cycle`` is read as ``push`` with a one-line notice on stderr."""
    def parse(text):
        from rcmodel.studies import families

        try:
            return families.resolve(text, allowed=allowed)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    return parse


POS_MM = number("position", -1500, 1500, "mm", position=True)
