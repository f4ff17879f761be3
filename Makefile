# Thin wrappers over scripts/ and CMake. `make demo` and `make test` each do all
# the set-up themselves: missing Debian packages, configure, build.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: all deps build test demo clean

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

clean:
	rm -rf $(BUILD)
