# twinlift: the two set-up commands are `make mission` and `make test` (README).
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
MISSION ?= examples/paper_mission.yaml
OUT     ?= results/paper_mission

.PHONY: install generate test test-all mission benchmark equations docs-figures check-docs clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $@

install: $(VENV)/.installed

## Rebuild generated/ from modeling/ (SymPy derivation -> CasADi functions, LaTeX).
generate: install
	PYTHONHASHSEED=0 $(PY) -m modeling.generate --out generated

## Tests run on every core (pytest-xdist; JOBS=1 for one process). Workers that need the same
## compiled step at once compile it once (twinlift.compiled: the build's lock).
JOBS ?= auto

## The fast tests (a fresh machine: no TeX needed, empty compile cache; see README for the time).
test: install
	$(PY) -m pytest -q -n $(JOBS) -m "not slow"

## Every test, the slow tier too (regeneration, step variants, signals, examples, scripts).
test-all: install
	$(PY) -m pytest -q -n $(JOBS)

## Fly the paper's mission (trim, 112 s closed loop, results and figures in $(OUT)).
mission: install
	$(VENV)/bin/twinlift-sim $(MISSION) --out $(OUT) --overwrite

## Speed figures (README "Performance"); QUICK=1 for a short smoke run.
benchmark: install
	$(PY) scripts/benchmark.py $(if $(QUICK),--quick,)

## Every figure quoted in README.md and docs/, recomputed (docs/figures.json), and the check
## that the text quotes them as computed.
docs-figures: install
	$(PY) scripts/docs_figures.py --write
	$(PY) scripts/modes_figure.py --write-docs
	$(PY) scripts/robust_table.py --write

check-docs: install
	$(PY) scripts/docs_figures.py --check
	$(PY) scripts/modes_figure.py --check-docs
	$(PY) scripts/robust_table.py --check

## The derived equations as a PDF (needs pdflatex).
equations:
	@command -v pdflatex >/dev/null || { echo "make equations: pdflatex not found; install TeX (Debian: apt-get install texlive-latex-base)" >&2; exit 1; }
	cd generated && pdflatex -interaction=nonstopmode -output-directory /tmp equations.tex >/dev/null && echo "wrote /tmp/equations.pdf"

clean:
	rm -rf $(VENV) build *.egg-info results
