"""Published reference tables (twinlift/data/references.yaml), in one place.

table2(): the paper's Table 2, {h_ft: {column: deg}}; table4(): TM-85890 Table 4,
{airspeed_kt: {column: value}} (sticks in inches, longitudinal + aft; angles in deg).
"""

from __future__ import annotations

import functools

from ..io import tables


@functools.lru_cache(maxsize=None)
def _data() -> dict:
    return tables.document("twinlift:data/references.yaml")  # parsed once, with libyaml


def _table(name: str) -> dict:
    t = _data()[name]
    return {float(k): dict(zip(t["columns"], map(float, v))) for k, v in t["rows"].items()}


def table2() -> dict:
    """The paper's Table 2: {h (ft): {phi_deg, theta_deg, theta0_deg, B1s_deg, A1s_deg, theta0TR_deg}}."""
    return _table("paper_table2")


def table2_limits() -> dict:
    """Table 2's control limits, deg: {theta0: (min, max), ...}."""
    return {k: tuple(v) for k, v in _data()["paper_table2"]["limits_deg"].items()}


def table4() -> dict:
    """TM-85890 Table 4: {kt: {delta_e_in, delta_a_in, delta_c_in, delta_p_in, theta_deg, phi_deg}}."""
    return _table("tm85890_table4")


def source(name: str) -> str:
    return _data()[name]["source"]
