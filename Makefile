# One-command set-up: `make demo` runs the default job, `make test` the test suite.
PYTHON ?= python3
VENV ?= .venv
SCALE ?= demo
BIN := $(VENV)/bin

.PHONY: venv demo scenes test lint verify verify-campaign verify-claimed bench bench-peer bench-curve stability clean

$(BIN)/jetsph: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,mpi,workflow]"
	touch $@

venv: $(BIN)/jetsph

demo: venv            ## the paper campaign (snakemake --cores 2: cases A-E) and its HTML report; SCALE=smoke for the CI one
	$(BIN)/snakemake --cores 2 --config scale=$(SCALE)
	$(BIN)/snakemake --config scale=$(SCALE) --report results/report.html

scenes: venv          ## run every built-in scene at its default config into results/scenes
	for scene in poiseuille couette taylor_green hydrostatic static_droplet square_droplet shear_layer stratified_layer liquid_sheet open_channel separated_layers atomizer; do $(BIN)/jetsph run $$scene || exit 1; done

test: venv            ## lint and the test suite
	$(BIN)/ruff check src tests benchmarks docs/examples
	$(BIN)/ruff format --check src tests benchmarks docs/examples
	$(BIN)/python -m pytest -q || { rc=$$?; [ $$rc -eq 5 ] && echo "pytest collected no tests" >&2; exit $$rc; }

verify: venv          ## the verification suite over the full resolution ladders
	$(BIN)/jetsph verify --csv results/verification.csv

verify-campaign: venv ## the verification ladder as a campaign: charts of accuracy against cost
	$(BIN)/snakemake --cores 2 --configfile config/config.yaml config/verification.yaml --config scale=$(SCALE)
	$(BIN)/snakemake --configfile config/config.yaml config/verification.yaml --config scale=$(SCALE) --report results/verification/report.html

verify-claimed: venv  ## the claimed rungs the test suite leaves out (pytest's slow tier)
	$(BIN)/python -m pytest -q -s -m slow tests/test_verification.py

stability: venv       ## the stability map alone (docs/stability.md); SCALE=smoke for the 2-min one
	$(BIN)/snakemake --cores 2 --configfile config/config.yaml config/stability.yaml --config scale=$(SCALE)
	$(BIN)/snakemake --configfile config/config.yaml config/stability.yaml --config scale=$(SCALE) --report results/stability/report.html

bench: venv           ## particle-steps per second and memory per particle
	$(BIN)/jetsph bench

bench-peer: venv      ## the same cases in PySPH and jetsph per core (docs/performance.md)
	$(BIN)/python -m pip install --quiet -e ".[peer]"
	$(BIN)/python benchmarks/bench_peer.py

bench-curve: venv     ## cost per particle-step against N (1e4 to 1e6), one thread, by pass
	$(BIN)/python benchmarks/cost_curve.py

clean:
	rm -rf results .pytest_cache .ruff_cache .hypothesis
