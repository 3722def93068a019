# The two front-door commands: `make demo` (set up, run the main job) and `make test`.
.PHONY: setup demo test bench-render bench-cpp bench-score bench-scale
VENV := .venv
PY := $(VENV)/bin/python

setup:
	bash scripts/setup.sh

demo: setup
	$(VENV)/bin/wavebench demo

test: setup
	$(PY) -m pytest -q

bench-render: setup
	$(PY) -m generator.bench

bench-cpp: setup
	$(PY) -m detector_adapters.reference_cpp.bench

bench-score: setup
	$(PY) -m benchmark.bench_score

bench-scale: setup
	$(PY) -m suites.bench_scale
