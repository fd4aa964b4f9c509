# The README's two commands for a fresh machine, and their set-up:
#   make demo   venv + build + the lecture's worked examples on built-in models
#   make test   venv + test dependencies + every check (Rust, no_std, Python vs Pinocchio)

VENV        ?= .venv
PYTHON      ?= python3
PY          := $(VENV)/bin/python
PIP         := $(VENV)/bin/pip
MATURIN     := $(VENV)/bin/maturin
export VIRTUAL_ENV := $(abspath $(VENV))
NO_STD_TARGET := thumbv7em-none-eabihf

.PHONY: demo test soak develop browser docs wheel-check rust-test no-std mcu python-test bench bench-cpp compare clean

$(VENV)/.created:
	$(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q "maturin>=1.9.4,<2" "numpy>=1.24"
	touch $@

$(VENV)/.test-deps: $(VENV)/.created
	$(PIP) install -q "pytest>=7" "mypy>=1.10" "pin>=3" "example-robot-data>=4" "scipy>=1.10" "hypothesis>=6" \
		"tqdm>=4.60" "roboticstoolbox-python>=1.1" "matplotlib>=3.5" \
		"viser>=1.0" "yourdfpy>=0.0.56" "trimesh>=4" "dask[array]>=2024.1" "distributed>=2024.1" "pdoc>=14"
	touch $@

# headless Chromium for the 3-D viewer's browser test (Debian's package; needs root and apt)
browser:
	@command -v chromium >/dev/null 2>&1 || (apt-get install -y -q --no-install-recommends chromium >/dev/null 2>&1 \
		|| (apt-get update -q >/dev/null 2>&1 && apt-get install -y -q --no-install-recommends chromium >/dev/null 2>&1)) \
		|| echo "browser: could not install chromium (apt-get install chromium); the viewer's browser test will fail"

develop: $(VENV)/.created
	$(MATURIN) develop --release -q

# the demo saves its figures with matplotlib (the optional extra limbkin[plot])
$(VENV)/.demo-deps: $(VENV)/.created
	$(PIP) install -q "matplotlib>=3.5" "tqdm>=4.60"
	touch $@

demo: $(VENV)/.demo-deps develop
	$(PY) -m limbkin demo

# proptest draws from a fixed seed here, so a failure reproduces (make soak draws fresh cases)
PROPTEST_RNG_SEED ?= 20261214
rust-test:
	cargo fmt --all --check
	cargo clippy --workspace --all-targets -- -D warnings
	PROPTEST_RNG_SEED=$(PROPTEST_RNG_SEED) cargo test --workspace
	@# the fuzz harness (outside the workspace) against the current API, on stable: an API
	@# change that breaks it fails here, not only in the nightly fuzz-smoke
	cargo check -q --manifest-path fuzz/Cargo.toml --lib

no-std:
	cargo build -p limbkin-core --no-default-features --features libm
	@# no allocator in the dependency graph of the no-alloc build
	@if cargo tree -p limbkin-core --no-default-features --features libm -e features,normal 2>/dev/null \
		| grep -E 'feature "(alloc|std)"'; then \
		echo "error: alloc or std is enabled in the no-alloc build (above)"; exit 1; \
	fi
	@rustup target list --installed 2>/dev/null | grep -qx $(NO_STD_TARGET) \
		|| rustup target add $(NO_STD_TARGET) \
		|| echo "note: rustup target add $(NO_STD_TARGET) failed"
	@if rustup target list --installed 2>/dev/null | grep -qx $(NO_STD_TARGET); then \
		cargo build -p limbkin-core --no-default-features --features libm --target $(NO_STD_TARGET); \
	else \
		echo "skipping the $(NO_STD_TARGET) build: that target is not installed and could not be added"; \
	fi

# the no-allocator firmware on an emulated Cortex-M4 (QEMU), compared with the f64 host build
mcu:
	examples/mcu/run.sh
	@if [ -f examples/mcu/target/qemu-output.txt ]; then \
		cargo run -q --release -p limbkin-core --example mcu_reference -- examples/mcu/target/qemu-output.txt; \
	else \
		echo "mcu: no firmware output to compare (skipped above)"; \
	fi

python-test: $(VENV)/.test-deps develop browser
	$(PY) -m mypy.stubtest limbkin
	$(PY) -m mypy python/limbkin
	$(PY) -m pytest -q python/tests README.md

test: $(VENV)/.test-deps rust-test no-std mcu python-test docs wheel-check

# the API reference: pdoc from the Python docstrings (target/docs/python), rustdoc of the
# core with warnings as errors (target/doc)
DOC_MODULES := limbkin limbkin.builder limbkin.results limbkin.plot \
	limbkin.viz limbkin.dask limbkin.cli
# (limbkin documents the modules of its __all__ itself: path, robots, human)
docs: $(VENV)/.test-deps develop
	RUSTDOCFLAGS="-D warnings" cargo doc -q --no-deps -p limbkin-core
	$(PY) -W error::UserWarning -m pdoc -o target/docs/python $(DOC_MODULES)
	@echo "docs: target/docs/python/limbkin.html and target/doc/limbkin_core/index.html"

# the abi3 wheel and the sdist build; the wheel installs into a fresh virtualenv (numpy and
# tqdm from the index) and passes a smoke test run from outside the source tree
WHEEL_VENV := target/wheel-check/venv
wheel-check: $(VENV)/.created
	rm -rf target/wheel-check target/wheels
	$(MATURIN) build -q --release --out target/wheels
	$(MATURIN) sdist --out target/wheels
	@ls target/wheels/*-abi3-*.whl target/wheels/*.tar.gz
	$(PYTHON) -m venv $(WHEEL_VENV)
	$(WHEEL_VENV)/bin/pip install -q target/wheels/*-abi3-*.whl
	cd /tmp && $(abspath $(WHEEL_VENV))/bin/python $(abspath python/tests/wheel_smoke.py) $(abspath tests/models/panda.urdf)
	@# the sdist alone builds a wheel (a clean compile from its own sources, ~2 min)
	$(WHEEL_VENV)/bin/pip wheel -q --no-deps -w target/wheel-check/from-sdist target/wheels/*.tar.gz
	@ls target/wheel-check/from-sdist/*-abi3-*.whl

# the random-model property tests at 10-25x their make-test size (minutes)
soak: $(VENV)/.test-deps develop
	LIMBKIN_SOAK=1 cargo test --release -p limbkin-core --test limbkin_core_tests random_models
	LIMBKIN_SOAK=1 $(PY) -m pytest -q python/tests/test_random_models.py

bench:
	cargo bench -p limbkin-benches

# Eigen and the URDF headers Pinocchio was built with (the pin wheel ships neither)
$(VENV)/.cpp-deps: $(VENV)/.test-deps
	$(PIP) install -q "cmeel-eigen>=3.4,<4" "cmeel-urdfdom-headers>=3,<4"
	touch $@

# limbkin (Rust) vs Pinocchio (C++): same URDFs and states, alternating rounds, one ratio table
bench-cpp: $(VENV)/.cpp-deps
	$(PY) benches/cpp/compare.py

# limbkin vs pin (and dynibo, installed here if the index has it) from Python, one run;
# writes benches/results/latest.json
compare: $(VENV)/.test-deps develop
	-$(PIP) install -q "dynibo>=0.5" || echo "compare: dynibo not installable; comparing with pin only"
	$(PY) benches/compare.py

clean:
	rm -rf $(VENV) target

# cargo-fuzz targets of limbkin-core (fuzz/ is its own workspace; RELIABILITY-fuzzing.md).
# Needs a nightly toolchain and cargo-fuzz; without them both targets say so and succeed.
#   make fuzz         each target for FUZZ_SECONDS (new inputs kept in fuzz/target/corpus)
#   make fuzz-smoke   each target over fuzz/corpus and fuzz/regressions, then briefly
FUZZ_TARGETS       ?= urdf_bytes urdf_structured dh_builder algorithms
FUZZ_SECONDS       ?= 300
FUZZ_SMOKE_SECONDS ?= 20
FUZZ_FLAGS         := -timeout=1 -rss_limit_mb=2048 -print_final_stats=1
FUZZ_CHECK = \
	if ! cargo +nightly --version >/dev/null 2>&1; then \
		echo "$@: skipped: no nightly toolchain (rustup toolchain install nightly)"; exit 0; fi; \
	if ! cargo +nightly fuzz --version >/dev/null 2>&1; then \
		echo "$@: skipped: cargo-fuzz is not installed (cargo install cargo-fuzz)"; exit 0; fi

.PHONY: fuzz fuzz-smoke

fuzz:
	@$(FUZZ_CHECK); \
	cd fuzz && cargo +nightly fuzz build && for t in $(FUZZ_TARGETS); do \
		mkdir -p target/corpus/$$t; \
		cargo +nightly fuzz run $$t target/corpus/$$t corpus/$$t -- \
			$(FUZZ_FLAGS) -max_total_time=$(FUZZ_SECONDS) || exit 1; \
	done

fuzz-smoke:
	@$(FUZZ_CHECK); \
	cd fuzz && cargo +nightly fuzz build && for t in $(FUZZ_TARGETS); do \
		rm -rf target/smoke/$$t; mkdir -p target/smoke/$$t; \
		r=; if [ -d regressions/$$t ]; then r=regressions/$$t; fi; \
		cargo +nightly fuzz run $$t target/smoke/$$t corpus/$$t $$r -- \
			$(FUZZ_FLAGS) -max_total_time=$(FUZZ_SMOKE_SECONDS) || exit 1; \
	done
