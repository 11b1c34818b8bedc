"""Twin-lift linearization (twinlift.linear) and modes (twinlift.linear.modal), docs/modes.md.

Fast tier (about 40 s): the reduced model's size and basis independence, the linear model
against the nonlinear continuous closed loop (RK4 with projection) for the three loops,
mode names, the single-helicopter hover modes of docs/sas.md, the slow load-swing mode,
the CLI, the dynamic rotor (its rotor roots against their formulas, the unstable pitch pair
against the step's, the faster pitch-rate loop that removes it). Slow: the compiled step against its own linearization (building the step's
graph takes 10 s), elastic cables, the swing half-life measured on the nonlinear plant.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from conftest import EX, ROOT

DT = 0.0125
K = 800  # 10 s
#: output scale for "which channels a response excites": 1 ft ~ 1 deg ~ 100 lb
OUT_SCALE = np.r_[np.ones(8), np.full(6, 180 / math.pi), np.full(4, 0.01)]


@pytest.fixture(scope="module")
def mission():
    from twinlift import Mission
    return Mission.from_yaml(EX / "paper_mission.yaml")


@pytest.fixture(scope="module")
def op(mission):
    from twinlift import linear
    return linear.operating_point(mission)


@pytest.fixture(scope="module")
def lins(mission, op):
    from twinlift import linear
    return {loop: linear.linearize(mission, loop, op=op) for loop in linear.LOOPS}


def _relative_error(Y_lin, dY):
    """Worst max-over-time error / peak response over the channels the response excites
    (scaled peak at least 10 % of the largest): (error, channel index)."""
    err = np.abs(Y_lin - dY).max(axis=1)
    peak = np.abs(dY).max(axis=1)
    big = np.flatnonzero(peak * OUT_SCALE >= 0.1 * np.max(peak * OUT_SCALE))
    rel = err[big] / peak[big]
    j = int(np.argmax(rel))
    return float(rel[j]), int(big[j])


# ------------------------------------------------------------------------------ size, basis

def test_reduced_model_has_the_states_the_constraints_leave(lins, op):
    from twinlift import linear, signals
    rank = np.linalg.matrix_rank(linear.constraint_jacobian(op.x0, op.p))
    assert rank == 8  # 4 lengths and their rates
    for loop, lin in lins.items():
        ni = len(lin.integral_outputs)
        assert lin.basis.n == signals.NX - rank == 40
        assert lin.n_states == 40 + ni and lin.A.shape == (40 + ni, 40 + ni)
        assert lin.B.shape == (lin.n_states, 8) and lin.C.shape == (18, lin.n_states)
        assert len(set(lin.state_names)) == lin.n_states
        # the 48-state Jacobian maps the tangent space into itself: A T = T A_r
        assert lin.invariance_error < 1e-9
        # the reduction removes the spurious roots of g'' = 0: 8 fewer near-zero roots
        z_full = np.sum(np.abs(np.linalg.eigvals(lin.A_full)) < 1e-6)
        z_red = np.sum(np.abs(lin.eigenvalues()) < 1e-6)
        assert z_full - z_red == 8, (loop, z_full, z_red)
    assert lins["outer"].integral_outputs == (0, 1, 2, 3, 4, 5)  # Table 3: K_I on xbar ... dz
    assert set(lins["bare"].basis.dependent) == {"z3", "phi3", "x3", "z4", "zd3", "p3", "xd3", "zd4"}


def test_eigenvalues_do_not_depend_on_the_basis(mission, op, lins):
    from twinlift import linear
    for loop, lin in lins.items():
        other = linear.linearize(mission, loop, op=op, basis="orthonormal")
        assert other.basis.kind == "orthonormal" and other.n_states == lin.n_states
        assert np.allclose(other.basis.T.T @ other.basis.T, np.eye(40), atol=1e-12)
        a = np.sort_complex(np.round(lin.eigenvalues(), 7))
        b = np.sort_complex(np.round(other.eigenvalues(), 7))
        assert np.max(np.abs(a - b)) < 1e-6, loop
        # transfer matrices agree too (same input-output model): the DC-free gain at 1 rad/s
        s = 1j
        G1 = lin.C @ np.linalg.solve(s * np.eye(lin.n_states) - lin.A, lin.B) + lin.D
        G2 = other.C @ np.linalg.solve(s * np.eye(other.n_states) - other.A, other.B) + other.D
        assert np.allclose(G1, G2, rtol=1e-6, atol=1e-9 * np.abs(G1).max())


def test_state_space_has_named_signals(lins):
    pytest.importorskip("control", reason="python-control (pyproject: control>=0.10) is not installed")
    from twinlift import signals
    lin = lins["outer"]
    sys = lin.ss()
    assert sys.nstates == lin.n_states and sys.ninputs == 8 and sys.noutputs == 18
    assert list(sys.input_labels) == list(signals.CONTROLS)
    assert list(sys.output_labels) == list(signals.OUTPUTS) + ["T1", "T2", "T3", "T4"]
    assert list(sys.state_labels) == list(lin.state_names)
    assert np.allclose(sys.A, lin.A) and np.allclose(sys.D, lin.D)


def test_arrays_and_mat_file(lins, tmp_path):
    from scipy.io import loadmat
    from twinlift import linear
    lin = lins["outer"]
    assert "xi_xbar" in lin.state_names and "x1" in lin.state_names and "z4" not in lin.state_names
    arr = lin.arrays()
    assert arr["A"] is lin.A and arr["T"].shape == (48, 40)
    path = tmp_path / "outer.mat"
    lin.save_mat(path)
    back = loadmat(path)
    assert np.allclose(back["A"], lin.A) and np.allclose(back["D"], lin.D)
    assert [str(np.asarray(s).ravel()[0]) for s in back["state_names"].ravel()][:3] == list(lin.state_names[:3])
    stick = linear.linearize(None, "sas", inputs="stick", op=lin.op)
    assert stick.input_names[0] == "delta_c_1"
    assert np.allclose(stick.B, lins["sas"].B @ linear.mixing_matrix(lin.op))


def test_outer_law_does_not_depend_on_the_lagged_control_at_the_trim(lins):
    assert lins["outer"].lag_gain < 1e-9


def test_bad_arguments_are_config_errors(mission, op):
    from twinlift import ConfigError, linear
    with pytest.raises(ConfigError, match="loop"):
        linear.linearize(mission, "inner", op=op)
    with pytest.raises(ConfigError, match="basis"):
        linear.tangent_basis(op.x0, op.p, "inelastic", "qr")


# ------------------------------------------------------------------------------ linear vs nonlinear

#: perturbation size per loop (multiplies the pattern below). The bare airframe diverges
#: (drift-apart, doubling in 1.8 s) and the bare and SAS loops have neutral translation
#: and heading, which second-order forces of the undamped suspension modes drive: the
#: sizes keep the nonlinear part of 10 s below 5 % (the error scales with the size,
#: test_error_is_second_order).
SIZE = {"bare": 1e-3, "sas": 1e-2, "outer": 0.3}


def _perturbation(lin, size):
    """A tangent-space initial perturbation: load 1 ft off along x, helicopter 1 0.5 ft to
    the side, 0.3 deg of roll, the load moving at 0.2 ft/s (times size)."""
    ix = {n: i for i, n in enumerate(lin.state_names)}
    q = np.zeros(lin.n_states)
    q[ix["x4"]], q[ix["y1"]], q[ix["phi1"]], q[ix["xd4"]] = 1.0, 0.5, math.radians(0.3), 0.2
    return lin.full_state(q * size)


def _pulses(size):
    """Blade-angle pulses of 0.2 deg x size: collective of helicopter 1 (0-0.5 s), lateral
    cyclic of helicopter 2 (1-1.5 s), longitudinal cyclic of helicopter 1 (2-2.5 s)."""
    d = np.zeros((8, K))
    a = math.radians(0.2) * size
    d[0, 0:40], d[5, 80:120], d[2, 160:200] = a, a, -a
    return d


@pytest.mark.parametrize("loop", ["bare", "sas", "outer"])
@pytest.mark.parametrize("case", ["initial", "pulses"])
def test_linear_matches_nonlinear_within_5_percent(op, lins, loop, case):
    from twinlift import linear
    lin = lins[loop]
    nl = linear.NonlinearLoop(op, loop, DT)
    size = SIZE[loop] * (3 if case == "pulses" else 1)
    dx = _perturbation(lin, size) if case == "initial" else np.zeros(48)
    d = _pulses(size) if case == "pulses" else np.zeros((8, K))
    X, Y = nl.run(dx, d)
    q0 = lin.reduced_state(X[:, 0] - op.x0)
    Yl, _ = linear.linear_response(lin, q0, d, DT)
    rel, j = _relative_error(Yl, Y - lin.y0[:, None])
    assert rel < 0.05, (loop, case, linear.OUTPUT_NAMES[j], rel)


def test_error_is_second_order(op, lins):
    """The linear model is the exact first-order model: a ten times smaller perturbation
    leaves a ten times smaller relative error."""
    from twinlift import linear
    lin = lins["sas"]
    nl = linear.NonlinearLoop(op, "sas", DT)
    out = []
    for size in (0.1, 0.01):
        X, Y = nl.run(_perturbation(lin, size), np.zeros((8, K)))
        Yl, _ = linear.linear_response(lin, lin.reduced_state(X[:, 0] - op.x0), np.zeros((8, K)), DT)
        out.append(_relative_error(Yl, Y - lin.y0[:, None])[0])
    assert 5 < out[0] / out[1] < 20, out


@pytest.fixture(scope="module")
def setup(mission):
    return mission.prepare()


@pytest.fixture(scope="module")
def step_lin(setup):
    from twinlift import linear
    return linear.linearize_step(setup)


def _fly_step(setup, x0, K_=K):
    from twinlift import signals
    from twinlift.flight import simulate
    s0 = simulate.carried_state(setup.structure, x0, setup.trim.u, setup.plant_aero, setup.rho)
    from twinlift import linear
    cmd = linear.operating_point(setup).cmd
    cmds = np.repeat(cmd[:, None], K_, axis=1)
    S, OUT = setup.stepper.run_steps(s0, cmds, np.zeros((signals.AIR.size, K_)), setup.constants())
    out = signals.STEP_OUT.split(OUT)
    return np.vstack([out["y"], out["T"]])


@pytest.mark.slow
def test_compiled_step_matches_its_linearization(setup, step_lin, lins):
    """The paper's closed loop as flown (compiled step: lagged rotor state, Heun, 80 Hz) from
    a perturbed trim, against linearize_step's discrete model (5 %); the continuous outer
    model keeps the positions within 5 % but not the attitudes (the one-step rotor lag
    takes damping from the 2.8 rad/s pitch modes: docs/modes.md)."""
    from twinlift import linear, model
    lin = lins["outer"]
    x0 = model.project(setup.trim.x + _perturbation(lin, 0.1), setup.mission.parameters)
    Y = _fly_step(setup, x0)
    dY = Y - lin.y0[:, None]
    n = step_lin.basis.n
    s = np.zeros(step_lin.Phi.shape[0])
    s[:n] = step_lin.basis.L @ (x0 - setup.trim.x)
    Yd = np.empty_like(Y)
    for k in range(K):
        Yd[:, k] = step_lin.C @ s
        s = step_lin.Phi @ s
    rel, j = _relative_error(Yd, dY)
    assert rel < 0.05, (linear.OUTPUT_NAMES[j], rel)
    Yc, _ = linear.linear_response(lin, lin.reduced_state(x0 - setup.trim.x), np.zeros((8, K)), DT)
    pos = slice(0, 8)
    err = np.abs(Yc[pos, :K] - dY[pos]).max(axis=1) / np.maximum(np.abs(dY[pos]).max(axis=1), 1e-12)
    big = np.abs(dY[pos]).max(axis=1) > 0.1 * np.abs(dY[pos]).max()
    assert err[big].max() < 0.05


@pytest.mark.slow
def test_step_and_continuous_roots_agree_but_for_the_lag(step_lin, lins):
    lam = step_lin.continuous()
    slow = lam[np.abs(lam) < 50]       # the 8 lag roots sit near -400 1/s
    assert len(lam) - len(slow) == 8
    cont = lins["outer"].eigenvalues()
    # the slow swing mode is the same in both
    for e in (-0.0121 + 0.3791j,):
        assert np.min(np.abs(slow - e)) < 2e-3 and np.min(np.abs(cont - e)) < 2e-3


# ------------------------------------------------------------------------------ modes

def test_mode_coordinates_span_the_configuration(lins):
    from twinlift.linear import modal
    lin = lins["bare"]
    W = modal.coordinate_matrix(lin.x0)
    assert W.shape == (20, 24)
    assert np.linalg.matrix_rank(W @ lin.basis.T[:24, :20]) == 20


def test_mode_names_from_synthetic_shapes():
    from twinlift.linear import modal
    keys = list(modal.COORDINATES)

    def c(**kw):
        v = np.zeros(len(keys), complex)
        for k, val in kw.items():
            v[keys.index(k)] = val
        return v
    assert modal.name_of(-0.01 + 0.4j, c(pend_across=1.0)) == "load pendulum (across the bar) oscillation"
    assert modal.name_of(0.4, c(sep_along=1.0, psi3=0.3)) == "drift-apart divergence"
    assert modal.name_of(-0.5, c(psi3=1.0)) == "bar yaw subsidence"
    assert modal.name_of(-2 + 2j, c(phi1=1.0, phi2=-0.9)) == "helicopter roll (opposed) oscillation"
    assert modal.name_of(-2 + 2j, c(phi1=1.0, phi2=0.9)) == "helicopter roll (in phase) oscillation"
    assert modal.name_of(0.05 + 0.3j, c(trans_along=1.0, pend_along=0.6)) == \
        "translation (along the bar) unstable oscillation with load pendulum (along the bar)"
    assert modal.name_of(0j, c(psi1=1.0)) == "helicopter yaw (helicopter 1) (neutral)"


def test_hover_mode_names(lins):
    """The modes of the paper's hover that docs/modes.md discusses, found by name."""
    from twinlift.linear import modal
    bare, sas, outer = (modal.modes(lins[k]) for k in ("bare", "sas", "outer"))
    drift = modal.find(bare, "drift-apart divergence")
    assert 0.3 < drift.eig.real < 0.5 and drift.t_double < 3
    assert [m.name for m in bare if m.eig.real > 0][-1].startswith("drift-apart")
    assert sum(m.eig.real > 0 for m in bare) == 3    # 5 unstable roots: 2 pairs and the drift-apart
    unstable_sas = [m for m in sas if m.eig.real > 0]
    assert len(unstable_sas) == 1 and unstable_sas[0].name == "bar yaw divergence"
    assert all(m.eig.real < 1e-6 for m in outer)     # the outer loop is stable (neutral roots aside)
    assert modal.find(outer, "neutral").multiplicity == 6
    # the suspension's high-frequency modes, against the fixed-hook estimates of
    # atmosphere-and-envelope.md section 4 (3.58, 5.91 rad/s across, 6.69 along)
    for ml in (bare, sas, outer):
        w = [m.omega_n for m in ml if m.period is not None and m.omega_n > 3 and m.zeta < 0.01]
        for ref in (3.58, 5.91, 6.69):
            assert min(abs(x - ref) / ref for x in w) < 0.015, (ref, w)


def test_slow_load_swing_is_a_lightly_damped_closed_loop_mode(lins):
    """The paper's closed loop: the load's slow swing (period about 14 s, half-life 20-70 s
    after a 100-ft move, scripts/swing_damping.py) is a lightly damped mode."""
    from twinlift.linear import modal
    ml = modal.modes(lins["outer"])
    swing = modal.slowest_oscillation(ml, "load pendulum", max_zeta=0.1)
    assert 12 < swing.period < 20 and 20 < swing.t_half < 100 and swing.zeta < 0.05
    assert swing.shares["load pendulum"] > 0.1 and "load pendulum" in swing.name
    print(f"slow swing: {swing.eig:.4f}, period {swing.period:.1f} s, half-life {swing.t_half:.1f} s, {swing.name}")


def test_docs_modes_tables_are_current(lins):
    """docs/modes.md quotes the tables the code gives (scripts/modes_figure.py --write-docs)."""
    import sys
    from twinlift.linear import modal
    sys.path.insert(0, str(ROOT / "scripts"))
    import modes_figure
    new = modes_figure.blocks(lins, {lp: modal.modes(lin) for lp, lin in lins.items()})
    text = modes_figure.DOC.read_text()

    assert modes_figure.comparable(modes_figure.update_doc(text, new)) == modes_figure.comparable(text), "run python scripts/modes_figure.py --write-docs"


# ------------------------------------------------------------------------------ one helicopter

def _doc_tables():
    """{(section, 'without'|'with'): [(eig, name)]} from docs/sas.md 6.1 and 6.2."""
    text = (ROOT / "docs" / "sas.md").read_text()
    out, sec, which = {}, None, None
    for line in text.splitlines():
        if line.startswith("### 6."):
            sec = line.split()[1]
        elif line.strip() in ("**without SAS**", "**with SAS**"):
            which = line.strip()[2:-2].split()[0]
        elif sec and which and re.match(r"^\| -?\d", line):
            cells = [c.strip() for c in line.strip("|").split("|")]
            m = re.match(r"(-?\d+\.\d+)(?: ± (\d+\.\d+)i)?", cells[0])
            out.setdefault((sec, which), []).append((complex(float(m.group(1)), float(m.group(2) or 0)), cells[1]))
        elif line.startswith("## 7"):
            break
    return out


def test_single_helicopter_hover_modes_still_match_docs_sas():
    from twinlift.linear import single as lz
    from twinlift.control import sas_gains
    docs = _doc_tables()
    assert set(docs) == {("6.1", "without"), ("6.1", "with"), ("6.2", "without"), ("6.2", "with")}
    gains, _ = sas_gains.load_sas()
    for sec, load in (("6.1", {}), ("6.2", {"force_ned": (0, 0, 12300), "point_body": (0, 0, 3.6)})):
        lin = lz.linearize(**load)
        for which, A in (("without", lin.A), ("with", lz.close_sas(lin, gains))):
            got = lz.modes(A)
            want = docs[(sec, which)]
            assert len(got) == len(want), (sec, which)
            for m, (e, name) in zip(got, want):
                assert abs(m.eig.real - e.real) < 1.5e-3 and abs(abs(m.eig.imag) - e.imag) < 1.5e-3, (sec, which, m.eig, e)
                assert m.name == name


# ------------------------------------------------------------------------------ CLI

def test_cli_json_and_errors(capsys, tmp_path):
    from twinlift.cli import modes as cli
    assert cli.main([str(EX / "paper_mission.yaml"), "--json", "--loops", "outer", "--mat", str(tmp_path / "m")]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["loops"]["outer"]["n_states"] == 46
    names = [m["name"] for m in d["loops"]["outer"]["modes"]]
    assert any("load pendulum" in n for n in names)
    assert (tmp_path / "m_outer.mat").stat().st_size > 0
    assert cli.main([str(EX / "paper_mission.yaml"), "--loops", "inner"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("twinlift-modes: --loops")
    assert cli.main([str(tmp_path / "missing.yaml")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_cli_table_and_figure(capsys, tmp_path):
    from twinlift.cli import modes as cli
    fig = tmp_path / "modes.png"
    assert cli.main([str(EX / "paper_mission.yaml"), "--figure", str(fig)]) == 0
    out = capsys.readouterr().out
    assert "bare airframe: 40 states" in out and "drift-apart divergence" in out
    assert fig.stat().st_size > 20_000


# ------------------------------------------------------------------------------ slow


# ---------------------------------------------------------------- the dynamic rotor (docs/uh60.md 11.7)

@pytest.fixture(scope="module")
def dynamic():
    from twinlift import Mission, linear
    m = Mission.from_yaml(EX / "paper_mission.yaml", ["system.rotor_model=dynamic"])
    op = linear.operating_point(m)
    return m, op, {loop: linear.linearize(m, loop, op=op) for loop in ("bare", "outer")}


def test_the_dynamic_rotor_linear_model_has_the_rotor_roots_of_an_independent_hover_model(dynamic):
    """system.rotor_model: dynamic adds each main rotor's five states to the continuous model,
    at rest at the trim (the plant's derivatives vanish there). At the paper's loaded hover the
    rotor block of A (body motion frozen) of each helicopter has, within 1 %, the roots of
    tests/hover_rotor_model.py (hand-derived from the sources, not from twinlift: Lock number,
    flap frequency, Pitt-Peters' three states with the moment forcing) at momentum theory's
    lambda_0 for its thrust 16,400 + 12,300 lb: the flapping-inflow pair -7.1 +/- 0.3j /s (the
    thrust-only forcing had -12.2 /s), the inflow-flapping pair -29.0 /s and the uniform inflow
    -20.0 /s."""
    import hover_rotor_model as HR
    from twinlift import linear, signals
    m, op, lins = dynamic
    nx, nr = signals.NX, signals.NR
    assert lins["bare"].state_names[-nr:] == signals.ROTOR_STATES and lins["bare"].n_states == 40 + nr
    assert lins["bare"].state_units[-nr:] == ("-", "-", "-", "rad", "rad") * 2
    plant = linear.plant_function(op)
    xd = np.array(plant(np.r_[op.x0, op.r0], op.u0)[0]).ravel()
    assert np.abs(xd[nx - 24:]).max() < 1e-8  # velocities' and rotor states' derivatives
    A = lins["bare"].A_full[nx:nx + nr, nx:nx + nr]
    lam0, Ah = HR.first_order(HR.WEIGHT + HR.CABLE_FORCE)
    ref = HR.roots(Ah)
    for h in (0, 1):
        k = slice(5 * h, 5 * h + 5)
        assert op.r0[5 * h] == pytest.approx(lam0, rel=0.01)
        roots = np.sort_complex(np.linalg.eigvals(A[k, k]))
        for g, r in zip(roots, ref):
            assert abs(g - r) < 0.01 * abs(r), (roots, ref)


def test_the_dynamic_rotors_slowest_flapping_mode_in_the_loaded_hover(dynamic):
    """Issue 30's check (twinlift-modes examples/paper_mission.yaml --set
    system.rotor_model=dynamic --loops bare): with the moment forcing the bare airframe's slowest
    mode named for the rotor flapping lies between -8.5 and -4.5 /s (-5.8 /s, coupled with the
    helicopters' roll; -10.5 /s with the thrust forcing only)."""
    from twinlift import modes
    _, _, lins = dynamic
    flap = [md for md in modes.modes(lins["bare"]) if md.name.startswith("rotor flapping")]
    slowest = max(flap, key=lambda md: md.eig.real)
    assert -8.5 < slowest.eig.real < -4.5, slowest


def test_the_dynamic_rotor_continuous_loop_has_the_steps_unstable_pitch_pair(dynamic):
    """Second formulation of the finding of docs/uh60.md 11.7: the continuous closed loop
    with the dynamic rotor has the unstable pairs the compiled step's linearization has
    (+0.55 and +0.52 /s at 2.82 rad/s; tests/test_mission.py): here +0.53 and +0.51 /s at
    2.85 rad/s, named as the helicopters' pitch with the rotor flapping; the quasi-steady
    plant's continuous loop has none (test_hover_mode_names)."""
    from twinlift.linear import modal
    _, _, lins = dynamic
    ml = modal.modes(lins["outer"])
    bad = [md for md in ml if md.eig.real > 0.05]
    assert len(bad) == 2
    for md in bad:
        assert 0.4 < md.eig.real < 0.65 and 2.6 < md.eig.imag < 3.1, md.eig
        assert md.name.startswith("helicopter pitch") and "with rotor flapping" in md.name
    assert {md.name.split()[2] for md in bad} == {"(in", "(opposed)"}
    fast = [md for md in ml if md.eig.real < -10]
    assert all(md.name.startswith("rotor") for md in fast) and sum(md.multiplicity for md in fast) >= 4



@pytest.mark.slow  # flies the dynamic rotor (about 5 s); the fast tier keeps the linear model's checks
def test_a_faster_pitch_rate_loop_makes_the_paper_controller_fly_the_dynamic_rotor():
    """The remedy of docs/uh60.md 11.7 (examples/paper_mission_dynamic_rotor.yaml): Table 3's
    gains with the pitch attitudes' K_D at 20 /s instead of 4 /s. The continuous outer loop
    against the dynamic rotor (with its moment forcing) at hover then has no root above
    +0.005 /s; at 18 /s the pitch pair is still unstable (measured +0.026 /s; +0.09 at 16 /s).
    The example's gains are Table 3's elsewhere."""
    from twinlift import Mission, config, linear
    from twinlift.control import feedback
    example = EX / "paper_mission_dynamic_rotor.yaml"
    KD = list(config.load(example).mission.gains.K_D)
    changed = [k for k in range(len(KD)) if KD[k] != feedback.TABLE3["K_D"][k]]
    assert changed == [9, 12] and KD[9] == KD[12] == 20.0  # theta1, theta2
    worst = {}
    for kd in (18.0, 20.0):
        gains = [kd if k in changed else v for k, v in enumerate(KD)]
        m = Mission.from_yaml(example, [f"mission.gains.K_D={gains}"])
        worst[kd] = float(np.max(linear.linearize(m, "outer").eigenvalues().real))
    assert worst[20.0] < 0.005 and worst[18.0] > 0.015


def test_the_controller_holds_the_dynamic_rotors_forward_flight_trim():
    """Against the dynamic rotor the controller's design model is that plant's quasi-steady
    limit (the steady inflow gradient with the moment forcing, like its trim): at a 20-kt trim the law gives the
    trim's control back (the outer loop's linearization needs it), where the uniform-inflow
    design model of the mission's data would not."""
    from twinlift import Mission, linear
    from twinlift.flight import simulate
    m = Mission.from_yaml(EX / "paper_mission.yaml", ["system.rotor_model=dynamic", "trim.airspeed_kt=20"])
    op = linear.operating_point(m)
    args = (op.x0, op.u0, np.zeros(14), op.cmd, op.air_controller, op.pc, op.a, op.rho, op.ctrl)
    u = np.array(linear.law_function(op)(op.x0, op.u0, np.zeros(14))).ravel()
    assert np.abs(u - op.u0).max() < 1e-9
    from twinlift.model.structure import Structure  # the quasi-steady rotor's design model
    uniform = np.array(simulate.control_law(Structure(controller_rotor=op.controller_rotor))(*args)[0]).ravel()
    assert np.abs(uniform - op.u0).max() > 1e-3

def test_the_nonlinear_loop_check_refuses_the_dynamic_rotor(dynamic):
    from twinlift import linear
    from twinlift.errors import ConfigError
    with pytest.raises(ConfigError, match="quasi-steady rotor only"):
        linear.NonlinearLoop(dynamic[1], "bare")

@pytest.mark.slow
def test_elastic_cables_keep_all_48_states():
    from twinlift import Mission, linear
    from twinlift.linear import modal
    m = Mission.from_yaml(EX / "elastic_cables.yaml")
    op = linear.operating_point(m)
    lin = linear.linearize(m, "sas", op=op)
    assert lin.n_states == 48 and lin.basis.kind == "full"
    ml = modal.modes(lin)
    assert any("cable stretch" in x.name for x in ml)
    # the cables' modes reach 140 rad/s: RK4 needs 1 ms to follow them (at 2.5 ms the tension
    # outputs are 12 % off, the linear model is not)
    nl = linear.NonlinearLoop(op, "sas", 0.001)
    Kc = 5000  # 5 s
    q = np.zeros(48)
    q[lin.state_names.index("xd4")] = 0.001
    X, Y = nl.run(q, np.zeros((8, Kc)))
    Yl, _ = linear.linear_response(lin, q, np.zeros((8, Kc)), 0.001)
    assert _relative_error(Yl, Y - lin.y0[:, None])[0] < 0.05


@pytest.mark.slow
def test_swing_half_life_on_the_nonlinear_plant_brackets_the_mode(lins):
    """Fly the 100-ft move of scripts/swing_damping.py (paper's controller) and measure the
    swing's half-life: it lies in the 20-100 s band of the linear mode (57 s)."""
    from twinlift import Mission
    from twinlift.analysis.scorecard import half_life
    m = Mission.from_yaml(EX / "paper_mission.yaml", [
        "mission.end_time_s=120", "output.figures=false", "mission.heading={policy: blended}",
        "mission.segments=[{channel: height, start_s: 0, duration_s: 6, target_ft: 25}, "
        "{channel: xbar, start_s: 6, duration_s: 40, target_ft: 100}]"])
    s = m.run().series
    t = s["t"].to_numpy()
    e = (s["x4"] - (s["x1"] + s["x2"]) / 2).to_numpy()
    h = half_life(t, e - e[-1], 46.0)
    assert 20 < h < 100, h


def test_swing_damping_option_damps_the_slow_swing_in_the_linear_model(mission, lins):
    """mission.swing_damping (sign chosen on the nonlinear runs, docs/controller.md section 8)
    moves the outer loop's slow swing (-0.0121 +- 0.379i, half-life 57 s) to the left: with
    the default gains no oscillatory root below 1.5 rad/s decays slower than in 15 s (issue
    13's target), and the closed loop stays stable. A second formulation of the sweep's
    finding."""
    from twinlift import linear

    def slow(lin):
        e = lin.eigenvalues()
        return e[(e.imag > 0.05) & (e.imag < 1.5)]

    assert slow(lins["outer"]).real.max() > -0.02          # the paper's loop: lightly damped
    damped = linear.linearize(mission.with_overrides({"mission.swing_damping": {"enabled": True}}), loop="outer")
    e = damped.eigenvalues()
    assert e.real.max() < 1e-6
    half_lives = math.log(2) / -slow(damped).real
    assert half_lives.max() < 15.0, half_lives


@pytest.mark.slow
def test_frozen_rotor_design_step_map_has_spectral_radius_1_49(mission):
    """docs/controller.md section 1: with the flapping frozen in the design model the
    inversion chases its own last step; the linearized step map at the trim has spectral
    radius 1.49 (so it diverges within a second), while the default quasi-steady design's
    has none outside the unit circle (the neutral roots sit on it)."""
    from twinlift import linear
    frozen = linear.linearize_step(mission.with_overrides({"mission.controller_rotor": "frozen"}).prepare())
    rho = np.abs(frozen.eigenvalues()).max()
    assert rho == pytest.approx(1.49, abs=0.005)
    default = linear.linearize_step(mission.prepare())
    assert np.abs(default.eigenvalues()).max() < 1.0 + 1e-6


# ------------------------------------------------- the one linear package (issue 26)

def _match(a, b) -> np.ndarray:
    """|a_i - b_j| of the one-to-one pairing of a with b that makes the sum smallest."""
    from scipy.optimize import linear_sum_assignment
    cost = np.abs(np.asarray(a)[:, None] - np.asarray(b)[None, :])
    i, j = linear_sum_assignment(cost)
    return cost[i, j]


def test_the_systems_modes_are_the_packages_mode_with_its_figures(lins):
    """linear.modes of the twin-lift system gives the Mode class one helicopter's modes are
    (tests/test_sas.py), reached under every name (linear.Mode, twinlift.modes.Mode,
    twinlift.linearize.Mode). The figures satisfy their definitions: |exp(eig t)| halves over
    t_half, doubles over t_double, falls by e over tau; the phase turns by 2 pi over a period.
    Shares over the model's groups (linear.GROUPS order; no rotor or cable groups for the
    quasi-steady plant on inelastic cables) and over its coordinates sum to 1."""
    import twinlift.linearize as old_single
    import twinlift.modes as old_modes
    from twinlift import linear
    from twinlift.linear import modal
    assert linear.Mode is modal.Mode is old_modes.Mode is old_single.Mode
    assert linear.modes is modal.modes is old_modes.modes
    order = list(linear.GROUPS)
    system_groups = [g for g in order if set(linear.GROUPS[g]) & set(modal.COORDINATES)]
    assert "rotor inflow" not in system_groups and "cable stretch" not in system_groups
    for loop, lin in lins.items():
        ml = linear.modes(lin)
        assert {type(m) for m in ml} == {linear.Mode}
        for m in ml:
            assert list(m.shares) == system_groups, (loop, m.name)
            assert sum(m.shares.values()) == pytest.approx(1.0) and sum(m.participation.values()) == pytest.approx(1.0)
            assert m.group == max(m.shares, key=m.shares.get)
            assert set(m.participation) <= set(modal.COORDINATES)
            e = m.eig
            if m.t_half is not None:
                assert abs(np.exp(e * m.t_half)) == pytest.approx(0.5)
            if m.t_double is not None:
                assert abs(np.exp(e * m.t_double)) == pytest.approx(2.0)
            if m.period is not None:
                assert e.imag * m.period == pytest.approx(2 * math.pi)
            if m.multiplicity == 1:
                assert abs(np.exp(e * m.tau)) == pytest.approx(math.exp(-1.0))
                assert m.zeta * m.omega_n == pytest.approx(-e.real)
                assert abs(m.coordinates[m.dominant]) == pytest.approx(1.0)
    drift = linear.find(linear.modes(lins["bare"]), "drift-apart divergence")
    assert drift.group == "drift-apart" and drift.t_half is None and drift.t_double > 0
    neutral = linear.find(linear.modes(lins["outer"]), "neutral")
    assert neutral.subspace and neutral.multiplicity == 6 and neutral.shape is None


def test_the_dynamic_rotors_system_modes_share_the_helicopters_rotor_groups(dynamic):
    """The twin-lift system with the dynamic rotor: its rotor modes fall in the groups one
    helicopter's do (tests/test_sas.py: "rotor inflow", "rotor flapping"), the rows of the one
    table that also list the system's rotor states; each is led by a rotor state, and every
    mode faster than 15 rad/s (the inflow's, docs/uh60.md 11.7) is one of them."""
    from twinlift import linear, signals
    ml = linear.modes(dynamic[2]["bare"])
    rotor = [m for m in ml if m.group in ("rotor inflow", "rotor flapping")]
    assert {m.group for m in rotor} == {"rotor inflow", "rotor flapping"}
    assert all(m.dominant in signals.ROTOR_STATES for m in rotor)
    assert all(m in rotor for m in ml if m.omega_n > 15.0)
    assert set(linear.GROUPS["rotor inflow"]) & set(signals.ROTOR_STATES) == \
        {n for n in signals.ROTOR_STATES if n.startswith("lambda")}
    assert list(ml[0].shares)[-2:] == ["rotor inflow", "rotor flapping"]


def test_the_packages_surface_and_the_old_names():
    """twinlift.linear offers the twin-lift and the one-helicopter linearizations, Mode,
    modes, table (python-control's manner: functions and classes at the package); the old
    names of the flat layout (twinlift.linearize.*, twinlift.modes.*) still give them."""
    import twinlift.linearize as old
    import twinlift.modes as old_modes
    from twinlift import linear
    from twinlift.linear import modal, single, twin
    for name in linear.__all__:
        assert getattr(linear, name) is not None, name
    assert linear.linearize is twin.linearize and linear.linearize_helicopter is single.linearize_helicopter
    assert old.linearize is linear.linearize_helicopter and old.Linearization is linear.HelicopterLinearization
    assert old.find_mode is linear.find and old.primary_mode is linear.primary_mode
    assert old_modes.table is linear.table and old_modes.find is linear.find
    lin = linear.linearize_helicopter()
    ml = linear.modes(lin)
    assert old.mode_table(ml) == linear.table(ml, columns=linear.HELICOPTER_COLUMNS, digits=3)
    assert old.axis_shares(ml[0]) == ml[0].shares
    assert [m.name for m in old.modes(lin.A)] == [m.name for m in ml]
    assert modal.table(ml).splitlines()[0].split(" | ")[-1] == "main shares |"


def test_modes_and_table_refuse_what_they_cannot_name(lins):
    from twinlift import ConfigError, linear
    with pytest.raises(ConfigError, match="state_names"):
        linear.modes(np.eye(9), ("u", "v", "w"))
    with pytest.raises(ConfigError, match="one helicopter"):
        linear.modes(lins["bare"], state_names=lins["bare"].state_names)
    step = linear.StepLinearization(np.eye(2), np.zeros((2, 8)), np.zeros((18, 2)), np.zeros((18, 8)),
                                    ("a", "b"), DT, lins["bare"].basis, lins["bare"].x0)
    with pytest.raises(ConfigError, match="discrete"):
        linear.modes(step)
    with pytest.raises(ConfigError, match="columns"):
        linear.table(linear.modes(lins["bare"]), columns=("eigenvalue", "tau_s"))


def test_the_continuous_state_spaces_are_the_arrays(lins):
    """TwinLinearization.ss() carries its arrays unchanged (python-control may not
    rescale or reorder them), continuous-time."""
    for lin in lins.values():
        sys_ = lin.ss()
        assert sys_.isctime(strict=True)
        for got, want in ((sys_.A, lin.A), (sys_.B, lin.B), (sys_.C, lin.C), (sys_.D, lin.D)):
            np.testing.assert_array_equal(got, want)


def test_the_step_linearizations_state_space_is_discrete_with_its_dt(lins):
    """StepLinearization.ss() on the exact zero-order-hold discretization of the SAS model
    (Phi = expm(A dt)): a discrete python-control StateSpace with the arrays unchanged, dt,
    and the continuous model's signal names; its poles are exp(lambda dt) of the continuous
    roots (the spectral mapping of expm: an independent route to them) to 1e-9."""
    import control
    from scipy.linalg import expm
    from twinlift import linear
    lin = lins["sas"]
    n, m = lin.B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = lin.A * DT, lin.B * DT
    E = expm(M)
    step = linear.StepLinearization(E[:n, :n], E[:n, n:], lin.C, lin.D, lin.state_names, DT, lin.basis, lin.x0)
    sysd = step.ss()
    assert sysd.isdtime(strict=True) and sysd.dt == DT
    for got, want in ((sysd.A, step.Phi), (sysd.B, step.Gamma), (sysd.C, step.C), (sysd.D, step.D)):
        np.testing.assert_array_equal(got, want)
    assert step.A is step.Phi and step.B is step.Gamma and step.n_states == n
    assert list(sysd.state_labels) == list(lin.state_names)
    assert list(sysd.input_labels) == list(lin.input_names) and list(sysd.output_labels) == list(lin.output_names)
    assert _match(control.poles(sysd), np.exp(lin.eigenvalues() * DT)).max() < 1e-9


@pytest.mark.slow
def test_the_compiled_steps_state_space_has_the_continuous_models_slow_poles(setup, step_lin, lins):
    """linearize_step(...).ss() of the paper's hover: discrete with the mission's time step,
    the arrays unchanged, the continuous outer loop's input and output names. Its poles
    against exp(lambda dt) of the continuous outer loop (a second formulation: continuous
    closed loop, no lag): the 28 roots below 2 rad/s (the formation, the suspension, the
    neutral ones) pair one to one with 28 of the step's within 5e-3 1/s (measured 1.8e-3
    1/s; the one-step rotor lag and the held control move the 2.8 rad/s pitch modes by about
    0.09 1/s, docs/modes.md section 3, so the band stops below them)."""
    import control
    lin = lins["outer"]
    sysd = step_lin.ss()
    assert sysd.isdtime(strict=True) and sysd.dt == setup.dt == DT
    for got, want in ((sysd.A, step_lin.Phi), (sysd.B, step_lin.Gamma), (sysd.C, step_lin.C), (sysd.D, step_lin.D)):
        np.testing.assert_array_equal(got, want)
    assert list(sysd.input_labels) == list(lin.input_names) and list(sysd.output_labels) == list(lin.output_names)
    assert list(sysd.state_labels[:lin.basis.n]) == list(lin.state_names[:lin.basis.n])
    z = control.poles(sysd)
    lam = lin.eigenvalues()
    slow = lam[np.abs(lam) < 2.0]
    z_slow = z[np.abs(np.log(z.astype(complex)) / DT) < 2.0]
    assert len(slow) == len(z_slow) == 28
    assert _match(z_slow, np.exp(slow * DT)).max() < 5e-3 * DT
