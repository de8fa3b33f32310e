# The two commands of the README. `make run` renders the main job; `make test` is every check
# CI runs (.ci/run calls exactly `make test`), the fuzz smoke run included (docs/fuzzing.md)
# and the smoke synthesis of one processor (rtl/synth/run.sh smoke, Yosys only, about a minute).
CARGO ?= cargo
PROOF := target/release/proof

.PHONY: run test deps build

deps:
	bash scripts/install-deps

build: deps
	$(CARGO) build --release --workspace

# The main job: the built-in demo scene through all three stages into demo.png.
run: build
	$(PROOF) render -o demo.png
	@echo "wrote demo.png"

# The last step fuzzes every reader for a bounded time (scripts/fuzz --smoke: 15 s a target,
# PROOF_FUZZ_SMOKE_SECONDS to change) and fails on any crash, panic, hang or abort.
test: deps
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings
	$(CARGO) test --workspace --release
	bash scripts/test-aarch64
	bash scripts/fuzz --smoke
	bash rtl/synth/run.sh smoke
