# Thin wrappers over scripts/ and CMake. `make demo`, `make test` and `make bench` each do all
# the set-up themselves: missing Debian packages, configure, build.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: all deps build test demo bench clean

all: build

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest -j$(JOBS) --output-on-failure

demo: build
	BUILD=$(BUILD) bash scripts/demo.sh

# Every benchmark, one table (out/bench/table.txt, out/bench/bench.json).
bench: build
	BUILD=$(BUILD) bash bench/run.sh

clean:
	rm -rf $(BUILD)
