"""Author the built-in motion library and write studio/data/motions/*.motion.json.

The code lives in the `tools/motions` package. Run: `python tools/make_motions.py`.
"""

from __future__ import annotations

from motions import main  # tools/ is this script's directory, so it is on sys.path

if __name__ == "__main__":
    raise SystemExit(main())
