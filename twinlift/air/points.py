"""The air each body meets over a mission: the mission file's atmosphere (twinlift.air.atmosphere)
sampled at the nominal positions of the aerodynamic points, as the step's air input.

Nominal positions: each point (signals.AIR_POINTS: rotor hubs, fuselage, stabilator and fin
of each helicopter, the bar and the load c.g.s) where the trim puts it, carried along the
commanded path (the commanded displacement of xbar, ybar and the load height, plus the
trim's steady velocity). The air is sampled there, not at the bodies' actual positions:
these differ by the tracking errors and the load's swing (a few feet in the paper's
mission, small next to the wind field's gust build-up lengths of hundreds of feet and
Dryden scale lengths of 25-1000 ft; in moderate turbulence the formation drifts about 30 ft
RMS from its commanded point: docs/atmosphere.md section 7.5), so the air of a whole mission is
computed before it flies and the compiled step takes it as an input (a new wind or seed never
recompiles). The reference point of the gust fronts (and of the 1-D turbulence record of
model dryden_line) is the load.

Turbulence (model dryden): three frozen Dryden fields (twinlift.air.dryden_field), one for the
two helicopters' ten points, one for the bar, one for the load (field_groups), each with
the intensities and scale lengths of its own height and convected by the mean wind there;
each point samples its group's field at its own nominal position.

The step's air input (signals.AIR) holds the plant's air (mean wind with shear, gusts,
turbulence) and the air the controller's model assumes (atmosphere.controller_knows: the
mean wind, or none).
"""

from __future__ import annotations

import math

import numpy as np

from .. import config, signals
from ..model import system
from ..aero import frames as fr
from ..aero.frames import DEG, KT


def spec(cfg: config.MissionFile):
    """The atmosphere of a mission file in the engine's terms (atmosphere.AtmosphereSpec:
    ft/s, rad): the mean wind, the gusts and, for model dryden_line, the 1-D turbulence
    record (model dryden's field: field_spec). The engine (scipy) is imported only for
    missions with weather."""
    from . import atmosphere as atm
    a = cfg.atmosphere
    gusts = tuple(atm.Gust(amplitude_fps=g.amplitude_fps, length_ft=g.length_ft, from_rad=g.from_deg * DEG,
                           start_s=g.start_s, vertical=g.vertical, hold_ft=g.hold_ft,
                           front_speed_fps=g.front_speed_fps) for g in a.gusts)
    turb = None
    vmin = atm.DEFAULT_MIN_CONVECTION_FPS
    if a.turbulence is not None:
        t = a.turbulence
        vmin = t.min_convection_fps
    if a.turbulence is not None and a.turbulence.model == "dryden_line":
        h = t.reference_height_ft if t.reference_height_ft is not None else reference_height(cfg)
        if t.sigma_fps is not None or t.scale_ft is not None:
            base = atm.dryden_parameters(h, atm.INTENSITY_W20_KT[t.intensity] * KT)
            sig = tuple(t.sigma_fps) if t.sigma_fps is not None else tuple(base[:3])
            L = tuple(t.scale_ft) if t.scale_ft is not None else tuple(base[3:])
            turb = atm.TurbulenceSpec(sigma_fps=sig, L_ft=L, seed=t.seed, height_ft=h)
        else:
            turb = atm.TurbulenceSpec(W20_fps=atm.INTENSITY_W20_KT[t.intensity] * KT, height_ft=h, seed=t.seed)
    return atm.AtmosphereSpec(wind_speed_fps=a.wind.speed_kt * KT, wind_from_rad=a.wind.from_deg * DEG,
                              shear=a.wind.shear, z0_ft=a.wind.z0_ft, gusts=gusts, turbulence=turb,
                              min_convection_fps=vmin)


def field_spec(cfg: config.MissionFile):
    """Model dryden's turbulence in the engine's terms (dryden_field.FieldSpec), or None
    (calm, or model dryden_line)."""
    t = cfg.atmosphere.turbulence
    if t is None or t.model != "dryden":
        return None
    from . import atmosphere as atm
    from . import dryden_field as dfield
    W20 = atm.INTENSITY_W20_KT[t.intensity] * KT
    common = dict(seed=t.seed, height_ft=t.reference_height_ft, min_convection_fps=t.min_convection_fps,
                  lines=t.lines if t.lines is not None else dfield.DEFAULT_LINES)
    return dfield.FieldSpec(W20_fps=W20, sigma_fps=None if t.sigma_fps is None else tuple(t.sigma_fps),
                            L_ft=None if t.scale_ft is None else tuple(t.scale_ft), **common)


def field_groups():
    """The groups of air points that sample one turbulence field each
    (dryden_field.PointGroup): the two helicopters' ten points (one field, so that their
    separation decorrelates them; height and speed from the two main rotor hubs), the bar,
    the load."""
    from .dryden_field import PointGroup
    names = signals.AIR_POINTS
    heli = tuple(k for k, n in enumerate(names) if n.endswith(("_1", "_2")))
    bar, load = names.index("bar"), names.index("load")
    return (PointGroup("helicopters", 0, heli, (names.index("mr_1"), names.index("mr_2"))),
            PointGroup("bar", 1, (bar,), (bar,)),
            PointGroup("load", 2, (load,), (load,)))


def reference_height(cfg: config.MissionFile) -> float:
    """Height (ft) at which the 1-D turbulence record's intensities and scales are taken
    (model dryden_line): the main rotors' at the trim (an engineering choice: the
    helicopters' rotors meet most of the air's forces), clamped to the low-altitude range
    10-1000 ft."""
    from ..model import geometry
    x = geometry.hover_state(config.merged_parameters(cfg), load_position=(0.0, 0.0, -cfg.trim.load_height_ft),
                                  psi_bar=cfg.trim.bar_heading_deg * DEG)
    from ..aero import uh60
    pts = trim_points(x, uh60.load_params(cfg.system.aero.uh60))
    height = -0.5 * (pts[signals.AIR_POINTS.index("mr_1"), 2] + pts[signals.AIR_POINTS.index("mr_2"), 2])
    return float(min(max(height, 10.0), 1000.0))


def point_arms(P_heli: dict) -> list:
    """Body-axis arms (ft) of a helicopter's five air points from its c.g."""
    return [np.array([float(v) for v in fr.arm(P_heli, pre)]) for pre in ("mr_hub", "tr_hub", "fus", "hs", "vf")]


def trim_points(x: np.ndarray, P_heli: dict) -> np.ndarray:
    """(12, 3) positions of the air points (ft, z down) in state x."""
    import casadi as ca
    R = [np.array(m) for m in system.body_rotations(ca.DM(x[:signals.NX1]))]
    arms = point_arms(P_heli)
    pts = []
    for n in (0, 1):
        cg = x[signals.body_position(n + 1)]
        pts += [cg + R[n] @ arm for arm in arms]
    pts += [x[signals.body_position(3)], x[signals.body_position(4)]]
    return np.array(pts)


def trim_velocity(cfg: config.MissionFile) -> np.ndarray:
    """The trim's common inertial velocity (ft/s): trim.airspeed_kt along trim.track_deg."""
    V = cfg.trim.airspeed_kt * KT
    chi = cfg.trim.track_deg * DEG
    return np.array([V * math.cos(chi), V * math.sin(chi), 0.0])


def trim_wind(cfg: config.MissionFile) -> np.ndarray:
    """The steady air input (36, ft/s) the trim is computed in: the mean wind (with shear)
    at the air points of the Eq. 59 configuration (heights differ from the trim's by the
    cables' inclination, a few feet: negligible in the shear profile)."""
    a = cfg.atmosphere
    if a.wind.speed_kt == 0.0:
        return system.still_air()
    from . import atmosphere as atm
    from ..model import geometry
    x0, y0 = cfg.trim.load_position_ft
    x = geometry.hover_state(config.merged_parameters(cfg), load_position=(x0, y0, -cfg.trim.load_height_ft),
                                  psi_bar=cfg.trim.bar_heading_deg * DEG)
    from ..aero import uh60
    pts = trim_points(x, uh60.load_params(cfg.system.aero.uh60))
    return atm.mean_wind(pts, spec(cfg)).ravel()


class Provider:
    """The step's air input for the times of a chunk (AIR.size x len(t))."""

    def __init__(self, setup):
        cfg = setup.cfg
        self.calm = cfg.atmosphere.calm()
        self.knows = cfg.atmosphere.controller_knows
        self.n = setup.n_steps
        self.warnings: list[str] = []  # pre-flight notes (mission.preflight_warnings)
        self.field = None  # model dryden's FormationTurbulence
        if self.calm:
            return
        from . import atmosphere as atm
        from ..aero import uh60
        self.spec = spec(cfg)
        self.p0 = trim_points(setup.trim.x, uh60.load_params(cfg.system.aero.uh60))  # (12, 3)
        self.velocity = np.asarray(setup.trim.velocity, float)
        self.segments = setup.segments
        self.gen = setup.command_generator()
        t_all = np.arange(self.n + 1) * setup.dt
        ref = self._displacement(t_all) + self.p0[-1]
        reach = float(np.abs(self.p0[:, :2] - self.p0[-1, :2]).max()) * math.sqrt(2.0) + 50.0
        self.mass = atm.AirMass(t_all, ref, self.spec, reach_ft=reach)
        fs = field_spec(cfg)
        if fs is not None:
            from . import dryden_field as dfield
            self.field = dfield.FormationTurbulence(t_all, self._points, field_groups(), fs, self.spec)
            self.warnings = list(self.field.warnings)

    def _displacement(self, t) -> np.ndarray:
        """(N, 3) commanded displacement of the formation from its trim position (ft, z down)."""
        d = np.zeros((np.size(t), 3))
        for k, ch in enumerate(signals.CHANNELS):
            disp = self.gen.channel(t, ch)[0]
            if ch == "height":
                d[:, 2] -= disp
            else:
                d[:, k] += disp
        return d + np.outer(t, self.velocity)

    def _points(self, t) -> np.ndarray:
        """(N, 12, 3) nominal positions: the trim's points turned with the formation's
        heading about the load and carried along the commanded displacement."""
        pf = self.gen.formation_heading(t)[0]
        rel = self.p0[None, :, :] - self.p0[-1]
        c, s = np.cos(pf)[:, None], np.sin(pf)[:, None]
        turned = np.stack([c * rel[..., 0] - s * rel[..., 1], s * rel[..., 0] + c * rel[..., 1],
                           np.broadcast_to(rel[..., 2], c.shape[:1] + rel.shape[1:2])], axis=-1)
        return self.p0[-1] + turned + self._displacement(t)[:, None, :]

    def __call__(self, t) -> np.ndarray:
        out = np.zeros((signals.AIR.size, np.size(t)))
        if self.calm:
            return out
        pts = self._points(t)
        av = self.mass.at(t, pts)
        total = av.total if self.field is None else av.total + self.field.at(t, pts)
        out[signals.AIR.slice("plant")] = total.reshape(len(t), -1).T
        if self.knows == "mean":
            out[signals.AIR.slice("controller")] = av.mean.reshape(len(t), -1).T
        return out


def provider(setup) -> Provider:
    return Provider(setup)
