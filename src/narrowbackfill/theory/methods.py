"""Registry of the earth-pressure methods by the names the command line and config use."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from narrowbackfill.theory import analytic, classic


class Method(NamedTuple):
    label: str
    solve: Callable
    lateral_stress: Callable


METHODS = {
    "paper": Method("Presented approach (Yang & Deng)", analytic.solve, analytic.lateral_stress),
    "rankine": Method("Rankine", classic.rankine, classic.rankine_lateral_stress),
    "coulomb": Method("Coulomb", classic.coulomb, classic.coulomb_lateral_stress),
    "arching": Method("Arching (Spangler & Handy)", classic.arching, classic.arching_lateral_stress),
    "full_width": Method("Thin layer, full width", classic.full_width, classic.full_width_lateral_stress),
}


def get_method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise ValueError(f"method = {name!r} is not one of {', '.join(METHODS)}") from None
