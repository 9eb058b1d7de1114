#!/usr/bin/env bash
# Builds the self-contained, one-folder bundle of the studio with PyInstaller into
# build/bundle/studio/ (packaging/studio.spec), then runs it: `studio --version` and
# `studio info` on the Hello World example. Needs .venv with PyInstaller (the `test` extras).
# Usage: bash packaging/build_bundle.sh
set -euo pipefail
cd "$(dirname "$0")/.."
python=${PYTHON:-.venv/bin/python}
out=build/bundle
start=$(date +%s)
"$python" -m PyInstaller --noconfirm --clean --log-level WARN \
  --distpath "$out" --workpath build/pyinstaller packaging/studio.spec
echo "build_bundle: built $out/studio in $(($(date +%s) - start)) s ($(du -sh "$out/studio" | cut -f1))"
"$out/studio/studio" --version
"$out/studio/studio" info projects_example/hello_world.eml
