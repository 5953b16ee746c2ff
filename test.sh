#!/usr/bin/env bash
# The project's tests, on a fresh clone: the Rust crate's (`cargo test --release`), then
# the Python package built into a local virtual environment and tested against the CLI.
# Needs a Rust toolchain, python3 (>= 3.9) with venv, and crates.io + PyPI.
#
#   ./test.sh            everything
#   VENV=DIR ./test.sh   use (or create) the virtual environment DIR (default .venv)
set -euo pipefail
cd "$(dirname "$0")"
VENV=${VENV:-.venv}
export PIP_DISABLE_PIP_VERSION_CHECK=1

echo "== cargo test --release"
cargo test --release
# The CLI the Python tests compare against: `cargo test` built it for the CLI tests
# (a separate `cargo build` would compile the crate again without the dev-dependencies'
# features).
[ -x target/release/smartdust ] || cargo build --release --bin smartdust

echo "== Python: virtual environment $VENV"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q maturin numpy pytest matplotlib nbclient nbformat ipykernel mypy
# Exactly what a user runs: pip builds the abi3 wheel with maturin (python/pyproject.toml).
"$VENV/bin/python" -m pip install -q ./python

echo "== stubtest: python/smartdust/_smartdust.pyi against the built extension"
"$VENV/bin/python" -m mypy.stubtest smartdust._smartdust

echo "== pytest python/tests"
"$VENV/bin/python" -m pytest python/tests -q -p no:cacheprovider

echo "== examples/python"
"$VENV/bin/python" examples/python/spsd1.py --out examples/python/out
"$VENV/bin/python" examples/python/fly_geo.py --out examples/python/out
"$VENV/bin/python" examples/python/run_notebook.py examples/python/spsd1.ipynb
