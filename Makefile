# The two commands of the README: `make demo` (the sample mission with 3 robots) and
# `make test` (every unit and rostest test). Both set up what is missing first.
SHELL := /bin/bash
.PHONY: build demo test test-long bench lint

build:
	@bash tools/setup.sh

demo: build
	@bash tools/demo.sh

test: build
	@bash tools/test.sh

# every test, with the long part of each seed sweep (CI runs this)
test-long: build
	@BITE_LONG=1 bash tools/test.sh

bench: build
	@bash tools/bench.sh

lint: build
	@source tools/env.sh && catkin_lint --strict -W2 .build/ws/src/bite
