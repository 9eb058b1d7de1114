"""The golden exports: the small project in tests/golden/ exported as VRML97, X3D, BML (each
target) and MOHO .dat must equal the files kept beside it byte for byte, so a change that alters
an export shows up as a diff to review (`python -m tools.make_golden` writes them again)."""

from __future__ import annotations

import difflib

import pytest

from tools.make_golden import GOLDEN, golden_exports

EXPECTED = sorted(p.name for p in GOLDEN.iterdir() if p.suffix in (".wrl", ".x3d", ".bml", ".dat"))


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    return golden_exports(tmp_path_factory.mktemp("golden"))


def test_every_format_and_bml_target_has_a_golden_file(exported: dict[str, bytes]) -> None:
    assert sorted(exported) == EXPECTED
    assert {"scene.wrl", "scene.x3d", "scene.dat", "scene.greta.bml"} <= set(EXPECTED)


@pytest.mark.parametrize("name", EXPECTED)
def test_the_export_is_byte_identical_to_its_golden_file(
    name: str, exported: dict[str, bytes]
) -> None:
    expected = (GOLDEN / name).read_bytes()
    if exported[name] != expected:
        diff = difflib.unified_diff(
            expected.decode("utf-8", "replace").splitlines(),
            exported[name].decode("utf-8", "replace").splitlines(),
            f"tests/golden/{name}",
            "exported",
            lineterm="",
            n=1,
        )
        shown = "\n".join(list(diff)[:40])
        pytest.fail(
            f"{name} differs from its golden file (review, then tools/make_golden):\n{shown}"
        )
