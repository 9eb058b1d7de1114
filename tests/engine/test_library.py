"""The motion library reads a motion only when it is used, under its file's name."""

from __future__ import annotations

from studio.engine.library import MotionLibrary, builtin_library
from studio.engine.motion_json import motion_from_json


def test_every_shipped_motion_is_named_as_its_file() -> None:
    lib = builtin_library()
    assert len(lib) >= 26
    for name in lib:
        assert lib[name].name == name


def test_imported_motions_shadow_and_extend_the_library() -> None:
    mine = motion_from_json(
        {"format": "studio-motion", "name": "walk", "duration_s": 2.0, "category": "mine"}, "x"
    )
    lib = builtin_library().with_motions([mine])
    assert lib["walk"].category == "mine" and "wave" in lib
    assert builtin_library()["walk"].category != "mine"
    assert MotionLibrary([mine]).closest("wlak") == ["walk"]


def test_a_motion_written_to_json_reads_back_whatever_its_duration() -> None:
    import numpy as np

    from studio.engine.motion_json import motion_to_json

    odd = motion_from_json(
        {
            "format": "studio-motion",
            "name": "odd",
            "duration_s": 4.3583159,
            "rotations": {
                "r_elbow": {"times": [0.0, 4.3583159], "euler_deg": [[0, 0, 0], [-30, 0, 0]]}
            },
        },
        "odd",
    )
    again = motion_from_json(motion_to_json(odd), "again")
    rot, _ = again.sample(np.array([again.duration_s]))
    assert again.duration_s == round(odd.duration_s, 6) and abs(rot[0, 0, 0]) > 0.2
