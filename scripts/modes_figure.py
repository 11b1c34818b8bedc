"""The twin-lift modes of docs/modes.md: tables, figures, and the blocks of the document.

    python scripts/modes_figure.py                    # figures and JSON into docs/figures/modes
    python scripts/modes_figure.py --quick --out /tmp/m   # the hover figure only (about 10 s)
    python scripts/modes_figure.py --write-docs       # also rewrite the tables in docs/modes.md
    python scripts/modes_figure.py --check-docs       # exit 1 if docs/modes.md's tables are stale

Writes OUT/modes_hover.png (eigenvalues of the bare airframe, the SAS loop and the paper's
outer loop at the paper's hover, and the main mode shapes), OUT/modes_hover.json (the three
mode tables) and, without --quick, OUT/modes_step.png (the continuous outer loop against
the linearized compiled step: what the one-step rotor lag changes) and OUT/modes_elastic.json.
docs/modes.md holds the tables between ``<!-- modes:NAME -->`` and ``<!-- /modes:NAME -->``.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from twinlift import Mission, linear  # noqa: E402
from twinlift.linear import modal  # noqa: E402
from twinlift.examples import path as example  # noqa: E402

DOC = ROOT / "docs" / "modes.md"
BLOCK = re.compile(r"(<!-- modes:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /modes:(?P=name) -->)", re.S)


def hover():
    m = Mission.from_yaml(example("paper_mission.yaml"), ["output.figures=false"])
    lins = linear.linearize_all(m)
    return m, lins, {lp: linear.modes(lin) for lp, lin in lins.items()}


def blocks(lins, tables) -> dict:
    """name -> the markdown each docs/modes.md block holds."""
    out = {lp: linear.table(tables[lp]) + "\n" for lp in tables}
    lin = lins["bare"]
    out["basis"] = (f"States: {lin.basis.n} of 48 (dependent: {', '.join(lin.basis.dependent)}); "
                    f"outer loop {lins['outer'].n_states} with the integral states "
                    f"{', '.join(n for n in lins['outer'].state_names if n.startswith('xi_'))}.\n")
    return out


def update_doc(text: str, new: dict) -> str:
    def sub(mt):
        name = mt.group("name")
        return mt.group(1) + new[name] + mt.group(4) if name in new else mt.group(0)
    return BLOCK.sub(sub, text)


def comparable(text: str) -> list:
    """The doc's lines with the shares column left out: within a repeated root (the two
    -0.0086 of the outer loop) the eigenvectors, so the shares, are any combination of
    each other and vary with the BLAS."""
    return [ln.rsplit("|", 2)[0] if ln.startswith("|") else ln for ln in text.splitlines()]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "figures" / "modes"), help="folder for figures and JSON")
    ap.add_argument("--quick", action="store_true", help="the hover figure and tables only")
    ap.add_argument("--write-docs", action="store_true", help="rewrite the tables of docs/modes.md")
    ap.add_argument("--check-docs", action="store_true", help="exit 1 if docs/modes.md's tables differ")
    args = ap.parse_args(argv)
    m, lins, tables = hover()
    new = blocks(lins, tables)
    if args.check_docs:
        text = DOC.read_text()
        if comparable(update_doc(text, new)) != comparable(text):
            print(f"{DOC}: the mode tables differ from what the code gives (run {Path(__file__).name} --write-docs)")
            return 1
        print(f"{DOC}: tables current")
        return 0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    modal.plot(lins, out / "modes_hover.png", tables)
    (out / "modes_hover.json").write_text(json.dumps({lp: linear.to_json(t) for lp, t in tables.items()}, indent=1))
    for lp, t in tables.items():
        print(linear.table(t, title=lp), "\n")
    if not args.quick:
        setup = m.prepare()
        step = linear.linearize_step(setup)
        lam = step.continuous()
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, 2, figsize=(11, 4))
        cont = lins["outer"].eigenvalues()
        for ax, lim in zip(axs, (((-5, 0.2), (-0.2, 8)), ((-0.7, 0.05), (-0.02, 1.0)))):
            ax.plot(cont.real, cont.imag, "^", mfc="none", color="tab:green", label="continuous outer loop")
            ax.plot(lam.real, lam.imag, "x", color="k", label="compiled step, log(z)/dt")
            ax.set_xlim(*lim[0])
            ax.set_ylim(*lim[1])
            ax.grid(alpha=0.3)
            ax.set_xlabel("Re (1/s)")
            ax.set_ylabel("Im (rad/s)")
        axs[0].legend(fontsize=8)
        axs[0].set_title("outer loop: continuous model vs discrete step")
        axs[1].set_title("slow roots")
        fig.tight_layout()
        fig.savefig(out / "modes_step.png", dpi=110)
        plt.close(fig)
        slow = lam[np.abs(lam) < 50]
        print("compiled step, continuous equivalents (|lambda| < 50):")
        print(np.round(np.sort_complex(slow[slow.imag >= -1e-9]), 4))
        em = Mission.from_yaml(example("elastic_cables.yaml"), ["output.figures=false"])
        el = linear.linearize_all(em)
        (out / "modes_elastic.json").write_text(json.dumps({lp: linear.to_json(linear.modes(v)) for lp, v in el.items()},
                                                           indent=1))
        print(linear.table(linear.modes(el["outer"]), title="elastic cables, outer loop"))
    if args.write_docs:
        DOC.write_text(update_doc(DOC.read_text(), new))
        print(f"rewrote the tables of {DOC}")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
