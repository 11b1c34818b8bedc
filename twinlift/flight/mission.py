"""A mission from its file to its results: the public entry point.

    import twinlift as tl
    m = tl.Mission.from_yaml("examples/paper_mission.yaml", overrides={"m4": 808})
    tr = m.trim()                 # the initial condition (Eq. 59, or steady flight in wind)
    run = m.run()                 # trim, compile (cached), fly: a twinlift.Run
    run.series["x4"], run.summary["claims"], run.failure
    run.save("results/x")         # timeseries.csv/.parquet, trim.json, summary.json, figures

Mission.prepare() builds the Setup (plant, parameters, trim, compiled step, commands, the
air each body meets); fly(setup) flies it chunk by chunk (fused path by default), streaming
rows to sinks, checking after each chunk for the run-time failures below.

Run-time failures (a run stops at the first offending step, keeps what it flew; the CLI
exits with status 4; RunFailure.kind in brackets): non-finite state [non_finite];
cable-length residual above failure.max_length_error_ft (inelastic) [length_error]; a
control saturated for longer than failure.max_saturation_s [saturation]; D's smallest
singular value below failure.min_singular_value (rank loss) [rank]; a cable tension at or
below failure.min_tension_lb with elastic cables (the paper's models assume taut cables)
[slack]; a helicopter roll or pitch beyond failure.max_attitude_deg [attitude] or a speed
beyond failure.max_airspeed_kt [airspeed] (outside the envelope the quasi-steady model is
used in).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..air import points as air_data
from ..control import commands, feedback, sas, sas_gains
from .. import compiled, config, signals
from ..model import equations, params as mb_params
from . import simulate, trim as twin_trim
from ..model import system
from ..aero import bar, load, uh60
from ..aero.frames import DEG, KT
from ..errors import ConfigError, RunFailure, TrimError


class Mission:
    """A validated mission, ready to trim and fly (Python's entry point to twinlift).

    Build one with :meth:`from_yaml` or :meth:`from_dict`; :meth:`with_overrides` returns a
    new validated mission with names as in ``--set`` (``{"m4": 850, "mission.integrator":
    "rk4"}``); an invalid value raises :class:`twinlift.ConfigError` with the one-line
    message the command line prints.

    Units: the mission file's (ft, s, deg, kt; heights up); inside, ft, slug, s, lb, rad
    with z down.
    """

    def __init__(self, cfg: config.MissionFile, source: str = "<mission>", document: dict | None = None):
        if not isinstance(cfg, config.MissionFile):
            raise TypeError(f"expected a twinlift.config.MissionFile, got {type(cfg).__name__} "
                            "(use Mission.from_yaml or Mission.from_dict)")
        self.config = cfg
        self.source = str(source)
        self._document = document if document is not None else cfg.model_dump(mode="json")
        self._trim = None

    # ------------------------------------------------------------ construction
    @classmethod
    def from_yaml(cls, path, overrides=None) -> "Mission":
        """Read a mission file; overrides: {name: value} or ["name=value", ...] as in --set."""
        source = str(path)
        doc = config.document(path)
        return cls._from_document(doc, source, overrides)

    @classmethod
    def from_dict(cls, d: dict, source: str = "<dict>", overrides=None) -> "Mission":
        """A mission from a mapping with the mission file's sections (missing keys: defaults)."""
        if not isinstance(d, dict):
            raise ConfigError(f"{source}: expected a mapping with the sections {', '.join(config.TOP_KEYS)}, "
                              f"got {type(d).__name__}")
        return cls._from_document(d, source, overrides)

    @classmethod
    def _from_document(cls, doc: dict, source: str, overrides) -> "Mission":
        if overrides is None:
            overrides = {}
        if isinstance(overrides, dict):
            doc2, touched = config.apply_values(doc, overrides, source)
        elif isinstance(overrides, (list, tuple)):
            doc2, touched = config.apply_overrides(doc, list(overrides), source)
        else:
            raise ConfigError(f"{source}: overrides: expected a mapping {{name: value}} or a list of "
                              f"'name=value', got {type(overrides).__name__}")
        return cls(config.parse(doc2, source, touched), source, doc2)

    def with_overrides(self, overrides) -> "Mission":
        """A new, validated mission with overrides ({name: value} or ["name=value"]) applied."""
        return self._from_document(self._document, self.source, overrides)

    def to_dict(self) -> dict:
        """The resolved mission (every key, defaults filled in), in the file's units."""
        return self.config.model_dump(mode="json")

    def __repr__(self) -> str:
        m = self.config.mission
        return (f"Mission({self.source!r}: {m.end_time_s:g} s at dt = {m.time_step_s:g} s, "
                f"{len(m.segments)} segments, {self.config.system.cables} cables)")

    # ------------------------------------------------------------ the model it defines
    @property
    def plant(self) -> system.Plant:
        """The structure: the cable model and the UH-60 model options of the data
        (system.Plant.of; the other data are run-time inputs)."""
        return system.Plant.of(self.config.system.cables, self.aero, self.config.system.rotor_model)

    @property
    def parameters(self) -> dict:
        """The plant's multibody parameters (names of twinlift.model.params), internal units."""
        return config.merged_parameters(self.config)

    @property
    def controller_parameters(self) -> dict:
        """The multibody parameters the controller's model assumes."""
        P = self.parameters
        P.update(self.config.mission.controller_model_parameters)
        return P

    @property
    def aero(self) -> np.ndarray:
        """The plant's aerodynamic data vector (system.AERO)."""
        a = self.config.system.aero
        return system.aero_vector(uh60.load_params(a.uh60), load.load_params(a.load), bar.bar_params(a.bar))

    @property
    def rho(self) -> float:
        return float(self.config.system.air_density_slug_ft3)

    @property
    def limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Blade-angle limits (lo, hi), rad, per helicopter (theta0, A1s, B1s, theta0TR)."""
        L = self.config.system.limits_deg
        lo = np.array([getattr(L, n)[0] for n in signals.CONTROL_NAMES]) * DEG
        hi = np.array([getattr(L, n)[1] for n in signals.CONTROL_NAMES]) * DEG
        return lo, hi

    def segments(self) -> list[commands.Segment]:
        """The mission's segments (targets relative to the start) as quintic moves (changes;
        ft, and rad for the heading channel), with the route's legs (twinlift.control.routes)."""
        from ..control import routes
        last = {ch: 0.0 for ch in (*signals.CHANNELS, "heading")}
        out = []
        for s in sorted(self.config.mission.segments, key=lambda s: s.start_s):
            scale = DEG if s.channel == "heading" else 1.0
            out.append(commands.Segment(s.channel, s.start_s, s.duration_s, (s.target - last[s.channel]) * scale))
            last[s.channel] = s.target
        if self.config.mission.route is not None:
            out += routes.route_segments(self.config.mission.route)[0]
        return out

    # ------------------------------------------------------------ trim, prepare, run
    def trim(self, enforce_limits: bool = True) -> twin_trim.TwinTrim:
        """The initial condition (twinlift.flight.trim): Eq. 59 hover in still air, else steady flight
        of the whole formation in the mission's steady wind (cached). enforce_limits False:
        return a trim whose blade angles lie beyond the limits instead of raising TrimError
        (for study: it cannot be flown)."""
        if not enforce_limits:
            c = self.config
            x4, y4 = c.trim.load_position_ft
            return twin_trim.trim(self.plant, self.parameters, self.rho, load_position=(x4, y4, -c.trim.load_height_ft),
                                  psi_bar=c.trim.bar_heading_deg * DEG, limits=self.limits, aero=self.aero,
                                  wind=air_data.trim_wind(c), velocity=air_data.trim_velocity(c))
        if self._trim is None:
            c = self.config
            x4, y4 = c.trim.load_position_ft
            try:
                tr = twin_trim.trim(self.plant, self.parameters, self.rho,
                                    load_position=(x4, y4, -c.trim.load_height_ft),
                                    psi_bar=c.trim.bar_heading_deg * DEG, limits=self.limits,
                                    aero=self.aero, wind=air_data.trim_wind(c),
                                    velocity=air_data.trim_velocity(c))
                tr.check_limits(*self.limits)
            except TrimError as exc:
                exc.source = self.source
                raise
            self._trim = tr
        return self._trim

    def control_vector(self, trim=None) -> np.ndarray:
        """The control law's parameter vector (signals.CTRL) for flying from trim (default
        the mission's): its gains (Eq. 58), limits, SAS (Eq. 44) and swing damping."""
        c = self.config
        tr = self.trim() if trim is None else trim
        sas_g, sas_auth = sas_gains.load_sas(c.system.sas.gains)
        if c.system.sas.authority_in is not None:
            sas_auth = np.asarray(c.system.sas.authority_in, float)
        if not c.system.sas.enabled:
            sas_g = np.zeros(6)
        return control_vector(tr, named_gains(c), self.limits, sas_g, sas_auth, c.mission.swing_damping.gains())

    def prepare(self, jit: bool = True, tiered: bool = True) -> "Setup":
        """Everything the flight needs: the trim, the compiled step, gains, commands, air.

        tiered: if the step is not compiled yet, fly on a quick -O0 build while the -O1
        library is built in the background for the next runs (twinlift.compiled; a
        campaign passes False: its many flights want the faster code at once).

        On a cold cache the trim is done while the compiler works on the control law (the
        step's largest part), so its time is hidden; a trim that fails then ends the
        compile (nothing is installed) and raises TrimError as before."""
        t0 = time.perf_counter()
        c = self.config
        m = c.mission
        done = []
        stepper = simulate.Stepper(self.plant, scheme=m.integrator, flapping=m.plant_flapping,
                                   design=m.controller_rotor, jit=jit, tiered=tiered,
                                   meanwhile=lambda: done.append(self.trim()))  # while the step compiles
        tr, trim_seconds = done[0], stepper.meanwhile_seconds
        y_trim = np.array(equations.fn("outputs")(tr.x[:signals.NX1])).ravel()
        gains = named_gains(c)
        lo, hi = self.limits
        ctrl = self.control_vector(tr)
        P, Pc = self.parameters, self.controller_parameters
        a = self.aero
        setup = Setup(mission=self, plant=self.plant, P=P, Pc=Pc, rho=self.rho, trim=tr, stepper=stepper,
                      gains=gains, ctrl=ctrl, p=mb_params.vector(P, c.system.cables),
                      pc=mb_params.vector(Pc, c.system.cables), a=a, ac=a, segments=self.segments(),
                      dt=m.time_step_s, n_steps=m.n_steps(), y_trim=y_trim, limits=(lo, hi),
                      trim_seconds=trim_seconds, prepare_seconds=time.perf_counter() - t0)
        setup.commands = commands.Commands(setup.segments, y_trim, tr.velocity, c.mission.heading, setup.dt)
        setup.air = air_data.provider(setup)
        setup.warnings = preflight_warnings(setup)
        for w in setup.warnings:
            compiled.notice(f"twinlift: warning: {self.source}: {w}")
        return setup

    def run(self, progress=False, stop=None, sinks=(), path: str = "fused", setup: "Setup | None" = None):
        """Trim, compile (cached) and fly the mission; returns a :class:`twinlift.Run`.

        progress: False, True (a bar on stderr) or a callable progress(t, t_end); stop: a
        callable returning a reason string to stop between chunks (interrupts); sinks:
        objects with write(rows) that receive the series as it is flown (e.g. a CSV
        writer). A run that stops early returns a Run with complete False and its failure
        (Run.raise_for_failure() raises it); the trim's failure raises TrimError."""
        from .run import Run
        t0 = time.perf_counter()
        setup = self.prepare() if setup is None else setup
        if progress is True:
            from ..io.progress import ProgressBar
            progress = ProgressBar()
        flight = fly(setup, sinks=sinks, path=path, progress=progress or None, stop_flag=stop)
        return Run(self, setup, flight, wall_seconds=time.perf_counter() - t0)


def control_vector(trim, gains: dict | None = None, limits=None, sas_g=None, sas_auth=None,
                   swing=(0.0, 0.0)) -> np.ndarray:
    """The control-law parameter vector (signals.CTRL) for flying from `trim`: gains
    {K_P, K_D, K_I} (default Table 3), limits (lo, hi) rad per helicopter (default the UH-60
    data's, paper Table 2), SAS gains and authority (default twinlift/data/sas.yaml), the
    load-swing damping gains along and across the bar (1/s; 0: the paper's controller)."""
    gains = {k: feedback.TABLE3[k] for k in ("K_P", "K_D", "K_I")} if gains is None else gains
    lo, hi = limits if limits is not None else uh60.control_limits(uh60.load_params())
    if sas_g is None or sas_auth is None:
        g0, a0 = sas_gains.load_sas()
        sas_g = g0 if sas_g is None else sas_g
        sas_auth = a0 if sas_auth is None else sas_auth
    return simulate.pack_ctrl(K_P=gains["K_P"], K_D=gains["K_D"], K_I=gains["K_I"], sas_gains=sas_g,
                              sas_authority=sas_auth, u_min=np.r_[lo, lo], u_max=np.r_[hi, hi],
                              sas_trim=sas.trim_sas_states(trim.x), u_trim=trim.u, swing=list(swing))


def preflight_warnings(setup) -> list[str]:
    """What the trim says before the flight: controls close to their limits (below
    mission.failure.min_trim_margin_deg) and rotor power above the UH-60A's ratings."""
    from ..aero import ratings
    out = []
    lo, hi = setup.limits
    bound = setup.cfg.mission.failure.min_trim_margin_deg
    u = setup.trim.u
    for i in range(2):
        for k, name in enumerate(signals.CONTROL_NAMES):
            v = u[4 * i + k]
            margin = min(v - lo[k], hi[k] - v) / DEG
            if margin < bound:
                side = "upper" if hi[k] - v < v - lo[k] else "lower"
                lim = (hi[k] if side == "upper" else lo[k]) / DEG
                out.append(f"the trim's {name}_{i + 1} = {v / DEG:.2f} deg is {margin:.2f} deg "
                           f"{'below' if side == 'upper' else 'above'} its {side} limit {lim:g} deg "
                           f"(mission.failure.min_trim_margin_deg = {bound:g}): a manoeuvre may saturate it")
    a = setup.a
    P_heli = system.aero_tables(a)[0]
    from ..aero import uh60 as _uh
    for i in range(2):
        z = setup.trim.z[system.NZ * i:system.NZ * (i + 1)]
        x = setup.trim.x
        R = [np.array(m) for m in system.body_rotations(x[:signals.NX1])]
        vb = R[i].T @ x[signals.body_velocity(i + 1)]
        air = setup.trim.air
        wind = [R[i].T @ air[signals.air_point(f"{p}_{i + 1}")] for p in signals.HELI_AIR_POINTS]
        _, _, p_mr, p_tr = _uh.wrench_and_power(vb, x[signals.body_rates(i + 1)], u[4 * i:4 * i + 4], z, P_heli,
                                                setup.rho, wind)
        hp = (float(p_mr) + float(p_tr)) / 550.0
        r = ratings.check_power(hp)
        if r:
            out.append(f"helicopter {i + 1} needs {hp:,.0f} hp at the trim: {r}")
    return out


def named_gains(cfg: config.MissionFile) -> dict:
    """K_P, K_D, K_I (Eq. 58, 14 each in the order of Eq. 50): the mission's, or Table 3
    (with the heading stiffness of mission.heading on psi1, psi2 under the blended policy,
    and the load-offset stiffness of mission.swing_damping on outputs 7 and 8 while it is on)."""
    g = cfg.mission.gains
    out = {k: np.array(getattr(g, k) if getattr(g, k) is not None else feedback.TABLE3[k], float)
           for k in ("K_P", "K_D", "K_I")}
    h = cfg.mission.heading
    if h.policy != "paper":
        for k, val in (("K_P", h.K_P), ("K_I", h.K_I)):
            if getattr(g, k) is None:
                out[k][list(signals.HEADINGS)] = val
    sw = cfg.mission.swing_damping
    if sw.enabled and g.K_P is None:
        out["K_P"][list(signals.LOAD_OFFSETS)] = sw.offset_K_P_per_s2
    return out


@dataclass
class Setup:
    """What a flight needs, in internal units (built by Mission.prepare)."""

    mission: Mission
    plant: system.Plant
    P: dict
    Pc: dict
    rho: float
    trim: twin_trim.TwinTrim
    stepper: simulate.Stepper
    gains: dict
    ctrl: np.ndarray
    p: np.ndarray
    pc: np.ndarray
    a: np.ndarray
    ac: np.ndarray
    segments: list
    dt: float
    n_steps: int
    y_trim: np.ndarray
    limits: tuple
    trim_seconds: float = 0.0
    prepare_seconds: float = 0.0
    air: object = None
    commands: object = None
    warnings: list = field(default_factory=list)

    def command_generator(self):
        """A fresh command generator (its heading filter starts at the trim)."""
        return commands.Commands(self.segments, self.y_trim, self.trim.velocity, self.cfg.mission.heading, self.dt)

    @property
    def cfg(self) -> config.MissionFile:
        return self.mission.config

    def constants(self) -> tuple:
        """The step's constant inputs: p, pc, a, ac, rho, c, dt."""
        return self.p, self.pc, self.a, self.ac, self.rho, self.ctrl, self.dt


@dataclass
class Flight:
    data: np.ndarray           # the series, steps x columns (results.columns())
    complete: bool
    failure: RunFailure | None = None
    interrupted: str | None = None
    wall_seconds: float = 0.0
    steps: int = 0
    final_state: np.ndarray | None = None
    extras: dict = field(default_factory=dict)

    def column(self, name: str) -> np.ndarray:
        from ..io.results import columns
        return self.data[:, columns().index(name)]


def _singular_values(D_flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(smallest singular value, numerical rank) of D at each step (NaN and 0 where D is not
    finite); the rank counts singular values above sigma_max max(14, 8) eps, numpy's rule."""
    D = D_flat.T.reshape(-1, signals.NU, signals.NY).transpose(0, 2, 1)  # column-major 14 x 8 per step
    smin = np.full(D.shape[0], np.nan)
    rank = np.zeros(D.shape[0])
    ok = np.all(np.isfinite(D), axis=(1, 2))
    if ok.any():
        sv = np.linalg.svd(D[ok], compute_uv=False)
        smin[ok] = sv.min(axis=1)
        tol = sv.max(axis=1, keepdims=True) * max(signals.NY, signals.NU) * np.finfo(float).eps
        rank[ok] = np.count_nonzero(sv > tol, axis=1)
    return smin, rank


class _Monitor:
    """The run-time checks (the module docstring), over chunks: the state of a saturation
    run (how many steps, since when, which control first) carries from chunk to chunk."""

    def __init__(self, setup: Setup):
        self.setup = setup
        self.f = setup.cfg.mission.failure
        self.sat_steps = 0
        self.sat_since = None          # (time s, "theta0_1 at its upper limit")
        kp = setup.gains["K_P"][list(signals.HEADINGS)]
        self.heading_stiff = bool(np.all(kp > 0))
        self.psi_trim = setup.trim.x[[signals.STATE.index("psi1"), signals.STATE.index("psi2")]]

    def check(self, t, X, out, yc):
        """(first failing step or None, cause, kind) of a chunk; t: its times."""
        setup, f = self.setup, self.f
        checks = []  # (mask over steps, kind, cause(k) -> str)
        nx = signals.NX
        finite = np.isfinite(X[:nx])
        finite_u = np.isfinite(out["u"])
        finite_D = np.isfinite(out["sigma_min"])
        bad = ~np.all(finite, axis=0) | ~np.all(finite_u, axis=0) | ~finite_D

        def why_bad(k):
            names = [signals.STATE[i] for i in np.flatnonzero(~finite[:, k])]
            names += [signals.CONTROLS[i] for i in np.flatnonzero(~finite_u[:, k])]
            names += [] if finite_D[k] else ["D"]
            more = f" and {len(names) - 4} more" if len(names) > 4 else ""
            return f"non-finite state or control (the closed loop diverged): {', '.join(names[:4])}{more}"
        checks.append((bad, "non_finite", why_bad))
        if setup.plant.cables == "inelastic":
            le = np.abs(out["length_error"])
            checks.append((le.max(axis=0) > f.max_length_error_ft, "length_error", lambda k: (
                f"cable-length residual {le[:, k].max():.3g} ft (cable {int(np.argmax(le[:, k])) + 1}) above "
                f"failure.max_length_error_ft = {f.max_length_error_ft:g} ft")))
        sv = out["sigma_min"]
        checks.append((sv < f.min_singular_value, "rank", lambda k: (
            f"D lost rank: smallest singular value {sv[k]:.3g} below failure.min_singular_value = "
            f"{f.min_singular_value:g}")))
        if setup.plant.cables == "elastic":
            T = out["T"]
            checks.append((T.min(axis=0) <= f.min_tension_lb, "slack", lambda k: (
                f"cable {int(np.argmin(T[:, k])) + 1} went slack: tension {T[:, k].min():.4g} lb at or below "
                f"failure.min_tension_lb = {f.min_tension_lb:g} lb (the elastic model assumes taut cables)")))
        att = X[list(signals.ATTITUDES), :] / DEG

        def why_att(k):
            j = int(np.argmax(np.abs(att[:, k])))
            return (f"{signals.ATTITUDE_NAMES[j]} = {_past(att[j, k], f.max_attitude_deg)} deg beyond "
                    f"failure.max_attitude_deg = "
                    f"{f.max_attitude_deg:g} deg (outside the model's envelope)")
        checks.append((np.abs(att).max(axis=0) > f.max_attitude_deg, "attitude", why_att))
        V = np.vstack([np.linalg.norm(X[sl], axis=0) for sl in signals.HELI_VELOCITY]) / KT
        checks.append((V.max(axis=0) > f.max_airspeed_kt, "airspeed", lambda k: (
            f"helicopter {int(np.argmax(V[:, k])) + 1} speed {_past(V[:, k].max(), f.max_airspeed_kt)} kt beyond "
            f"failure.max_airspeed_kt = {f.max_airspeed_kt:g} kt (outside the model's envelope)")))
        psi = X[[signals.STATE.index("psi1"), signals.STATE.index("psi2")], :]
        if self.heading_stiff:
            ref, what = yc[list(signals.HEADINGS)], "from its command"
        else:
            ref, what = self.psi_trim[:, None], "from the trim heading (headings only damped: Table 3's K_P = 0)"
        herr = np.degrees(np.abs((psi - ref + np.pi) % (2 * np.pi) - np.pi))
        checks.append((herr.max(axis=0) > f.max_heading_error_deg, "heading", lambda k: (
            f"helicopter {int(np.argmax(herr[:, k])) + 1} heading {_past(herr[:, k].max(), f.max_heading_error_deg)} "
            f"deg {what}, beyond "
            f"failure.max_heading_error_deg = {f.max_heading_error_deg:g} deg")))
        if f.max_power_hp is not None:
            P = np.vstack([out["power"][0] + out["power"][1], out["power"][2] + out["power"][3]]) / 550.0
            checks.append((P.max(axis=0) > f.max_power_hp, "power", lambda k: (
                f"helicopter {int(np.argmax(P[:, k])) + 1} needs {P[:, k].max():,.0f} hp, beyond "
                f"failure.max_power_hp = {f.max_power_hp:g} hp")))
        # saturation held longer than allowed (a run across chunk boundaries)
        sat = out["saturated"]
        sat_any = np.any(np.abs(sat) > 0, axis=0)
        n = sat_any.size
        long_sat = np.zeros(n, bool)
        runs = np.zeros(n, int)
        since = [None] * n
        run, first = self.sat_steps, self.sat_since
        for k in range(n):
            if sat_any[k]:
                if run == 0:
                    i = int(np.flatnonzero(sat[:, k])[0])
                    first = (float(t[k]), f"{signals.CONTROLS[i]} at its {'upper' if sat[i, k] > 0 else 'lower'} limit")
                run += 1
            else:
                run, first = 0, None
            runs[k], since[k] = run, first
            long_sat[k] = run * setup.dt > f.max_saturation_s

        def why_sat(k):
            at = [f"{signals.CONTROLS[i]} at its {'upper' if sat[i, k] > 0 else 'lower'} limit"
                  for i in np.flatnonzero(sat[:, k])]
            return (f"controls saturated for {runs[k] * setup.dt:.3g} s, longer than failure.max_saturation_s = "
                    f"{f.max_saturation_s:g} s ({', '.join(at)})")
        checks.append((long_sat, "saturation", why_sat))
        self.sat_steps, self.sat_since = run, first
        hit, cause, kind = None, None, None
        for mask, what_kind, why in checks:
            idx = np.flatnonzero(mask)
            if idx.size and (hit is None or idx[0] < hit):
                hit, cause, kind = int(idx[0]), why(int(idx[0])), what_kind
        if hit is not None and kind != "saturation" and since[hit] is not None:
            t0, which = since[hit]
            cause += f"; the controls had been saturated since t = {t0:.2f} s ({which} first)"
        return hit, cause, kind


def _past(value: float, limit: float) -> str:
    """value with 3 significant digits, or as many more as it takes (up to 8) to read
    different from the limit it has passed ("6.0004", not "6", beyond 6)."""
    for digits in range(3, 9):
        text = f"{value:.{digits}g}"
        if float(text) != float(f"{abs(limit):.{digits}g}") * (1 if value >= 0 else -1):
            return text
    return text


def fly(setup: Setup, sinks=(), path: str = "fused", progress=None, stop_flag=None) -> Flight:
    """Fly the mission. sinks: objects with write(rows) (e.g. results.CsvWriter), fed each
    chunk's rows; progress(t, t_end); stop_flag(): a reason string to stop (interrupt) or None.

    The series has a row per step (the state at the step's start, the control applied over
    it) and, when the run is complete or interrupted, a last row with the state it ended in
    and the control the controller would apply there: a 112-s mission at 0.0125 s has 8,961
    rows, from t = 0 to t = 112 s."""
    from ..io import results
    st = setup.stepper
    K = st.chunk
    ncols = len(results.columns())
    data = np.empty((setup.n_steps + 1, ncols))  # preallocated: no copy at the end
    s = simulate.carried_state(st.plant, setup.trim.x, setup.trim.u, setup.a, setup.rho,
                               setup.air(np.zeros(1))[signals.AIR.slice("plant"), 0])
    gen = setup.command_generator()
    monitor = _Monitor(setup)
    t0 = time.perf_counter()
    failure, interrupted = None, None
    done = 0
    m4 = setup.P["m4"]
    run = st.run_fused if path == "fused" else st.run_steps
    const = setup.constants()
    st.plant.check(setup.a, "the plant's aerodynamic data (setup.a)")
    st.plant.check(setup.ac, "the controller's aerodynamic data (setup.ac)")
    last_good, t_good = s[:signals.NX].copy(), 0.0  # the trim: good by construction
    rows = 0

    def chunk(s, t, final=False):
        yc, ycd, ycdd = gen(t)
        airs = setup.air(t)
        S, OUT = (st.run_steps if final else run)(s, np.vstack([yc, ycd, ycdd]), airs, *const)
        out = simulate.split_outputs(OUT)
        out["sigma_min"], out["rank_D"] = _singular_values(out["D"])
        X = np.hstack([s[:, None], S[:, :-1]])  # the state at the start of each step
        return S, out, X, airs, yc

    while done < setup.n_steps:
        n = min(K, setup.n_steps - done)
        t = (done + np.arange(n)) * setup.dt
        S, out, X, airs, yc = chunk(s, t)
        first, cause, kind = monitor.check(t, X, out, yc)
        if first is not None:
            n = first + 1  # keep the offending step: it shows the problem
            X, t, airs = X[:, :n], t[:n], airs[:, :n]
            out = {k: v[..., :n] for k, v in out.items()}
            yc = yc[:, :n]
        block = results.rows(t, X, out, yc, setup.trim.u, m4, airs)
        for sink in sinks:
            sink.write(block)
        data[rows:rows + block.shape[0]] = block
        rows += block.shape[0]
        done += n
        if first is not None:
            if first > 0:
                last_good, t_good = X[:signals.NX, first - 1], float(t[first - 1])
            failure = RunFailure(cause, float(t[-1]), last_good, kind, t_good)
            break
        last_good, t_good = X[:signals.NX, -1], float(t[-1])
        s = S[:, n - 1]
        if progress is not None:
            progress(done * setup.dt, setup.n_steps * setup.dt)
        if stop_flag is not None and done < setup.n_steps:
            interrupted = stop_flag()
            if interrupted:
                break
    if failure is None:
        if not np.all(np.isfinite(s[:signals.NX])):
            failure = RunFailure("non-finite state at the end of the last step (the closed loop diverged)",
                                 done * setup.dt, last_good, "non_finite", t_good)
        else:  # the last row: the state the run ended in (t_end, or the interruption)
            t = np.array([done * setup.dt])
            _, out, X, airs, yc = chunk(s, t, final=True)
            block = results.rows(t, X, out, yc, setup.trim.u, m4, airs)
            for sink in sinks:
                sink.write(block)
            data[rows:rows + 1] = block
            rows += 1
    return Flight(data=data[:rows], complete=failure is None and not interrupted, failure=failure,
                  interrupted=interrupted, wall_seconds=time.perf_counter() - t0, steps=done,
                  final_state=s)
