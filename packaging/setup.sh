#!/usr/bin/env bash
# Set up the studio on Debian 12: system packages (installed when run as root, named otherwise),
# then a virtual environment in .venv with the studio and its test tools.
# Usage: bash packaging/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

mapfile -t wanted < <(grep -v '^\s*#' packaging/debian-packages.txt | sed '/^\s*$/d')
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "ok installed" && continue
  # NodeSource's nodejs carries its own npm (and conflicts with Debian's): any npm will do.
  [ "$pkg" = npm ] && command -v npm >/dev/null && continue
  missing+=("$pkg")
done

if ((${#missing[@]})); then
  if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    echo "setup: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "setup: these Debian packages are missing; install them as root with:" >&2
    echo "  sudo apt-get install ${missing[*]}" >&2
  fi
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv with $($python --version)"
  "$python" -m venv .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -e '.[test]'

# X3DOM, the X3D browser the web page export ships (studio export --html): into the folder the
# studio looks in (studio/formats/write/html: STUDIO_X3DOM overrides it).
x3dom=x3dom@1.8.3
npm_dir=.venv/share/studio/npm
if [ -f "$npm_dir/node_modules/x3dom/x3dom.js" ] && grep -q '"version": "1.8.3"' "$npm_dir/node_modules/x3dom/package.json"; then
  :
elif command -v npm >/dev/null; then
  echo "setup: installing $x3dom (npm) into $npm_dir"
  npm install --prefix "$npm_dir" --no-audit --no-fund --silent "$x3dom"
else
  echo "setup: npm is missing, so the web page export (--html) is not installed" >&2
fi
echo "setup: done (.venv/bin/studio is ready)"
