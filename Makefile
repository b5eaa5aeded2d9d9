# Two commands for a fresh machine: `make repro` (every thesis result) and `make test`.
# Both create the virtual environment from requirements.lock when it is missing or stale.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CLUSTER_STAMP := $(VENV)/.installed-cluster

export OMP_NUM_THREADS := 1
export SOURCE_DATE_EPOCH := 0
export MPLBACKEND := Agg
# No on-screen GL anywhere; the one rendering stage (Figure 9.10) asks for EGL itself.
export MUJOCO_GL := disable

.PHONY: repro verify rebuild test bench venv cluster clean-venv

venv: $(STAMP)

$(STAMP): requirements.lock pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps -e .
	@# ompl 1.7.0's wheel leaves second copies of libompl.so* at the site-packages root; loading
	@# them crashes the interpreter at exit (architecture.md). The bindings link ompl.libs/ instead.
	$(BIN)/python -c "from selfconf.planning.sbl import stray_libraries as s; [p.unlink() for p in s()]"
	touch $(STAMP)

# The optional Ray backend (`make repro BACKEND=ray`; RAY_ADDRESS joins a running cluster), also what
# the tests of that backend need.
cluster: $(CLUSTER_STAMP)

$(CLUSTER_STAMP): $(STAMP) requirements-cluster.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c requirements.lock -r requirements-cluster.lock
	touch $(CLUSTER_STAMP)

# pipeline/repro.py: the plan and its cost, then dvc repro with the matrices in parallel processes.
# repro: what is out of date (a fresh clone with the shipped results: nothing); verify: re-derive
# everything downstream of training from the shipped policies and compare bytes; rebuild: all.
# TARGETS (optional): stages or patterns, with what they need (make repro TARGETS="ch12_summary ch6_*").
# BACKEND=ray: every run a Ray task (pipeline/cluster.py), on a local Ray or the cluster at RAY_ADDRESS.
# nproc alone obeys an exported OMP_NUM_THREADS (then make repro would run one job)
JOBS ?= $(shell env -u OMP_NUM_THREADS nproc)
TARGETS ?=
BACKEND ?= local
BACKEND_DEPS := $(STAMP) $(if $(filter ray,$(BACKEND)),$(CLUSTER_STAMP))
RUN := PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python pipeline/repro.py --jobs $(JOBS) --backend $(BACKEND)
repro: $(BACKEND_DEPS)
	$(RUN) $(TARGETS)

verify: $(BACKEND_DEPS)
	$(RUN) --mode verify $(TARGETS)

rebuild: $(BACKEND_DEPS)
	$(RUN) --mode rebuild $(TARGETS)

test: $(STAMP) $(CLUSTER_STAMP)
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python -m pytest -q

# The benchmarks' peers come from the optional `bench` extra, constrained to requirements.lock so that
# nothing the runtime pins is moved.
bench: $(STAMP) $(CLUSTER_STAMP)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c requirements.lock -e ".[bench]"
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_ism_core.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_env.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_naf_pendulum.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_naf_peers.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_switching_env.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_transfer_time.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_mpc.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_hybrid.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_population.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_ch9_matrix.py
	PATH="$(abspath $(BIN)):$$PATH" $(BIN)/python benchmarks/bench_cluster.py

clean-venv:
	rm -rf $(VENV)
