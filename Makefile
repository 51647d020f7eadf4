# fibernet — `make` reproduces the paper's figures; `make test` runs the tests and the CI checks.
# Every target drives the same binary; tasks are cached in results/store, so reruns are cheap.

CARGO        ?= cargo
TARGET_DIR   := $(or $(CARGO_TARGET_DIR),target)
FIBERNET     := $(TARGET_DIR)/release/fibernet
JOBS         ?= $(shell nproc 2>/dev/null || echo 1)
PROFILE      ?= paper
RUN          := $(FIBERNET) run --profile $(PROFILE) -j $(JOBS)
STAGES       := generate linear sweep extract fit claims plot

.PHONY: figures check test bench speed-report ci-gates prove-gate clean deps build $(STAGES)

figures: build                 ## all figures of the default profile `paper` (complete in the committed store: runs nothing)
	$(RUN)

check: build                   ## ci profile, then its fitted-exponent checks (non-zero exit on failure)
	$(FIBERNET) --results ci/results run --profile ci -j $(JOBS) --quiet --yes
	$(FIBERNET) --results ci/results check

test: build                    ## unit + integration tests, the committed store and publication (verify), then the ci checks
	$(CARGO) test --release
	$(FIBERNET) verify --profile paper
	$(MAKE) check

ci-gates: build               ## the CI gates from three seed sets (docs/claims.md "CI gates"): prints the ranges
	$(FIBERNET) --results ci/results run --profile ci -j $(JOBS) --quiet --yes
	$(FIBERNET) --results ci_scatter/results run --profile ci_scatter -j $(JOBS) --quiet --yes
	$(FIBERNET) --results ci_scatter2/results run --profile ci_scatter2 -j $(JOBS) --quiet --yes
	python3 scripts/ci_gates.py ci/results/claims.parquet ci_scatter/results/claims.parquet ci_scatter2/results/claims.parquet

prove-gate: build              ## each deliberate defect (mechanics::defect) must fail the CI gate
	scripts/prove_gate.sh $(JOBS)

bench:                         ## criterion benchmarks
	$(CARGO) bench

speed-report: build            ## the bench stage (speed against error), its two figures, docs/speed.md's tables
	$(RUN) --only speed_vs_error
	$(RUN) --only speed_scaling
	python3 scripts/speed_tables.py results docs/speed.md

$(STAGES): build               ## one stage and what it needs, e.g. `make sweep PROFILE=ci`
	$(RUN) --stage $@

build:                         ## one build for binary, tests and benches (same features: no second build)
	$(CARGO) build --release --all-targets

clean: build                   ## remove the task store (committed tables and figures stay)
	$(FIBERNET) clean

deps:                          ## what a fresh Debian machine needs (Rust toolchain assumed present)
	command -v $(CARGO) >/dev/null || { echo "error: cargo not found; install Rust (rustup or Debian's cargo)"; exit 1; }
	if command -v apt-get >/dev/null; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq build-essential pkg-config python3-pip lammps; fi
	python3 -m pip install --quiet pyarrow pandas 2>/dev/null || python3 -m pip install --quiet --break-system-packages pyarrow pandas
