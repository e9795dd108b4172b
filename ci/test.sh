#!/usr/bin/env bash
# Builds everything (Rust workspace and the Python wheel) and runs every test.
# Usage: ./ci/test.sh        (from the repository root; needs Rust, Python 3.11 with pip)
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
echo "== cargo test"
cargo test --workspace
echo "== wheel in a fresh venv"
venv="${TENDON_TEST_VENV:-target/test-venv}"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
"$venv/bin/pip" install --quiet ./crates/tendon-py
"$venv/bin/pip" install --quiet -r tests/python/requirements.txt
echo "== pytest"
(cd tests/python && "../../$venv/bin/python" -m pytest -q)
echo "== all tests passed"
