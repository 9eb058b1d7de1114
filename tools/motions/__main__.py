"""Run the motion library authoring: `python -m tools.motions` from the repository root."""

from __future__ import annotations

from . import main

if __name__ == "__main__":
    raise SystemExit(main())
