"""The UH-60A's ratings (twinlift/data/ratings.yaml, with sources): engines, transmission,
gross weight, hook. Runs are checked against them (a warning; a failure only on request)."""

from __future__ import annotations

from ..io import tables

RESOURCE = "twinlift:data/ratings.yaml"


def values() -> dict:
    """{name: value} of the ratings (hp, lb)."""
    return tables.values(RESOURCE)


def check_power(hp: float) -> str:
    """'' if hp (one helicopter's rotor shaft power, main + tail) is within both the
    transmission's and the engines' ratings, else what it exceeds."""
    r = values()
    over = [f"{name} {r[key]:,.0f} shp" for key, name in (("transmission_hp", "the transmission's rating"),
                                                           ("engines_hp", "the two engines' rating"))
            if hp > r[key]]
    return ("above " + " and ".join(over) + " (twinlift/data/ratings.yaml; before drive-train losses)") if over else ""
