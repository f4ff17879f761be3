# Thin wrappers over scripts/ and CMake. `make demo`, `make test` and `make bench` each do all
# the set-up themselves: missing Debian packages, configure, build.
BUILD ?= build
JOBS ?= $(shell nproc)
# Debug information: full (-g) or lines (-g1, a quicker build; CI's choice).
DEBUG_INFO ?= full

.PHONY: all deps build test demo bench soak fuzz sanitize clean

all: build

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEXG_DEBUG_INFO=$(DEBUG_INFO)
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest -j$(JOBS) --output-on-failure

demo: build
	BUILD=$(BUILD) bash scripts/demo.sh

# Every benchmark, one table (out/bench/table.txt, out/bench/bench.json).
bench: build
	BUILD=$(BUILD) bash bench/run.sh

# The long run: 500 episodes, every process's memory after each (out/soak/summary.txt).
soak: build
	BUILD=$(BUILD) bash bench/soak.sh

# libFuzzer on the launch parser, perception and the CDR reader, FUZZ_SECONDS (60) each (clang build in build-fuzz/).
fuzz: deps
	DEBUG_INFO=$(DEBUG_INFO) bash scripts/fuzz.sh

# The tests under ASan+UBSan (build-asan/, all but the two long fault runs) and TSan (build-tsan/, the runtime's).
sanitize: deps
	JOBS=$(JOBS) DEBUG_INFO=$(DEBUG_INFO) bash scripts/sanitize.sh

clean:
	rm -rf $(BUILD)
