"""Flying a kind python law (twinlift.control.python_law) sample by sample: the chunks of
twinlift.flight.fly, each flown from sample to sample on the compiled step of
python_law.held, the user's function called at each sample (python_law's docstring says
what it sees and how it flies)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import signals
from ..control.interface import NEXTRA
from ..control.python_law import Named, PythonController, Signals, returned
from ..errors import ConfigError
from .simulate import _ARG, _Buffered


class SampledFlight:
    """Flies a prepared mission's chunks for twinlift.flight.fly with a kind python law:
    ``run(s, cmds, airs, constants, steps, final, **per_step_inputs)`` -> (S, OUT) as
    Stepper.run_fused (module docstring)."""

    def __init__(self, setup, law: PythonController):
        st = setup.stepper
        self.setup, self.law = setup, law
        self.every = 1 if setup.timing is None else int(setup.timing.every)
        # the same compiled step, its fused form over one sample's steps (no compile)
        self.inner = dataclasses.replace(st, chunk=self.every, step=st.step, par=st.par, tiered=False,
                                         meanwhile=None)
        rc = st.run_constants
        cv = rc.slice("control_vector")
        params = st.structure.controller.layout()[0]
        off = cv.start + signals.CTRL.size + NEXTRA
        self._u = slice(off, off + signals.NU)
        self._v = slice(off + signals.NU, off + signals.NU + signals.NY)
        assert params.names == ["u_held", "v_held"]
        self._held_fused = None if st.par is None else _HeldFused(st, setup.constants(), self._u, self._v, self.every)
        self.k = signals.CTRL.unpack(np.asarray(setup.control_vector, float)[:signals.CTRL.size])
        self.state: dict = {}
        self.values = {n: (np.array(v) if isinstance(v, np.ndarray) else v) for n, v in law.values.items()}
        self.u = np.asarray(setup.trim.u, float).copy()     # held before the first sample (never used: step 0 is one)
        self.v = np.zeros(signals.NY)
        self.calls = 0
        self._probe = None

    def _probe_terms(self, s, cmd, air, extras, const):
        """y, ydot, u_sas, d_delta, D, fstar at the carried state s: the compiled step's
        outputs of one step from s (its state discarded; the held controls, which do not
        enter these, as they were at the first probe). The step is called through
        Function.buffer() on preallocated arrays (simulate._Buffered)."""
        st = self.setup.stepper
        if self._probe is None:
            b = _Buffered(st.step)
            rc = st.run_constants.unpack(const)
            n = 3 + len(extras)
            for i, v in enumerate(rc.values()):
                b.ins[n + i][:, 0] = v
            if st.par is not None:
                b.ins[-1][:, 0] = np.array(st.par.call(rc)["h"]).ravel()
            self._probe = b
        b = self._probe
        for i, v in enumerate((s, cmd, air, *extras)):
            b.ins[i][:, 0] = v
        b.evaluate()
        o = signals.STEP_OUT.unpack(b.outs[1][:, 0])
        return {"y": Named(o["y"], signals.OUTPUTS), "ydot": Named(o["ydot"], signals.OUTPUTS),
                "u_sas": Named(o["u_in"], signals.CONTROLS), "d_delta": o["sas_delta_in"].copy(),
                "D": o["D"].reshape((signals.NY, signals.NU), order="F"), "fstar": o["fstar"].copy()}

    def _sample(self, s, step, cmd, air, extras, const):
        setup = self.setup
        carried = setup.stepper.carried
        sv = carried.unpack(s)
        if setup.sensors is not None:
            delay = 0 if setup.timing is None else setup.timing.sensor_delay
            x = setup.sensors.measured(s[:, None], [step], carried, delay)[:, 0]
        else:
            x = sv["x"]
        c = Signals(t=step * setup.dt, step=step, dt=setup.dt, period=self.every * setup.dt, x=x,
                    u_prev=sv["u_prev"], xi=sv["xi"], cmd=signals.COMMAND.unpack(cmd), x_trim=setup.trim.x,
                    u_trim=self.k["u_trim"], u_min=self.k["u_min"], u_max=self.k["u_max"],
                    air=air[signals.AIR.slice("controller")], k=self.k, parameters=self.values, state=self.state,
                    probe=lambda: self._probe_terms(s, cmd, air, extras, const))
        try:
            out = self.law.function(c)
        except ConfigError:
            raise
        except Exception as exc:  # the user's function: whose, when and what, in one line
            raise ConfigError(f"controller law {self.law.origin} (kind python) failed at t = {c.t:.4g} s: "
                              f"{type(exc).__name__}: {' '.join(str(exc).split())[:300]}") from None
        self.calls += 1
        self.u, self.v = returned(out, self.law.origin, c.t, self.v)

    def run(self, s, cmds, airs, constants, steps, final=False, **given):
        st = self.inner
        K = cmds.shape[1]
        S = np.empty((st.carried.size, K))
        OUT = np.empty((signals.STEP_OUT.size, K))
        const = np.array(constants, float)
        const[self._u], const[self._v] = self.u, self.v   # held from the last sample (of an earlier chunk)
        ex_all = st._extras(K, **given)
        names = list(st.extra)
        steps = np.asarray(steps, int).ravel()
        s = np.asarray(s, float)
        j = 0
        while j < K:
            step = int(steps[j])
            if step % self.every == 0:
                self._sample(s, step, cmds[:, j], airs[:, j], [e[:, j] for e in ex_all], const)
                const[self._u], const[self._v] = self.u, self.v
            n = min(self.every - step % self.every, K - j)
            seg = {_ARG.get(nm, nm): e[:, j:j + n] for nm, e in zip(names, ex_all)}
            if final or n < self.every:
                S[:, j:j + n], OUT[:, j:j + n] = st.run_steps(s, cmds[:, j:j + n], airs[:, j:j + n], const, **seg)
            elif self._held_fused is not None:
                S[:, j:j + n], OUT[:, j:j + n] = self._held_fused.run(s, cmds[:, j:j + n], airs[:, j:j + n],
                                                                      [e[:, j:j + n] for e in ex_all], const)
            else:
                S[:, j:j + n], OUT[:, j:j + n] = st.run_fused(s, cmds[:, j:j + n], airs[:, j:j + n], const, **seg)
            s = S[:, j + n - 1]
            j += n
        return S, OUT


class _HeldFused:
    """The compiled step fused over one sample's N steps (CasADi mapaccum, as
    Stepper.fused) with the step's h (simulate.hoist: what depends on the run constants alone)
    an input instead of computed inside each call: h depends on the constants through the
    held controls only in a few entries, so ``h(held)`` is the run's par with every other
    constant substituted (a small function), and a sample costs its N steps plus that instead
    of the whole par (about 170 us a call measured on the paper's mission)."""

    def __init__(self, st, const, u_slice, v_slice, n: int):
        import casadi as ca
        rc = st.run_constants
        held = ca.SX.sym("held", signals.NU + signals.NY)
        k = ca.SX(ca.DM(np.asarray(const, float)))
        k[range(u_slice.start, u_slice.stop)] = held[:signals.NU]
        k[range(v_slice.start, v_slice.stop)] = held[signals.NU:]
        h = st.par.call(rc.unpack(k))["h"]
        self.h_of = _Buffered(ca.Function("held_h", [held], [h]))
        self.u_slice, self.v_slice = u_slice, v_slice
        s0, cmds = ca.MX.sym("s0", st.carried.size), ca.MX.sym("cmds", st.step.size1_in(1), n)
        airs = ca.MX.sym("airs", st.step.size1_in(2), n)
        ex = [ca.MX.sym(name, m, n) for name, m in st.extra.items()]
        kk, hh = ca.MX.sym("constants", rc.size), ca.MX.sym("h", h.shape[0])
        c = rc.unpack(kk)
        acc = st.step.mapaccum("steps", n, [0], [0])
        S, OUT = acc(s0, cmds, airs, *ex, *[ca.repmat(c[b], 1, n) for b in rc.block_names], ca.repmat(hh, 1, n))
        self.b = _Buffered(ca.Function(f"held_fused_{n}", [s0, cmds, airs, *ex, kk, hh], [S, OUT]))
        self._const = None

    def run(self, s, cmds, airs, extras, const):
        b = self.b
        s_in, cmd_in, air_in, *ex_in, k_in, h_in = b.ins
        if self._const is None or not np.array_equal(self._const, const):
            k_in[:, 0] = const
            f = self.h_of
            f.ins[0][:, 0] = np.r_[const[self.u_slice], const[self.v_slice]]
            f.evaluate()
            h_in[:, 0] = f.outs[0][:, 0]
            self._const = const.copy()
        s_in[:, 0] = s
        cmd_in[:] = cmds
        air_in[:] = airs
        for e, e_in in zip(extras, ex_in):
            e_in[:] = e
        b.evaluate()
        return b.outs[0].copy(), b.outs[1].copy()
