#!/usr/bin/env bash
# The whole test suite: lint, format, types, then pytest (Qt offscreen). Extra arguments go to pytest.
# Usage: bash packaging/check.sh [PYTEST ARGS...]
set -euo pipefail
cd "$(dirname "$0")/.."
export QT_QPA_PLATFORM=offscreen
echo "== ruff check"; .venv/bin/ruff check .
echo "== ruff format --check"; .venv/bin/ruff format --check .
echo "== mypy (strict)"; .venv/bin/mypy
echo "== pytest"; .venv/bin/python -m pytest -q "$@"
