"""Level of detail and culling in the preview, checked by pixels: near figures look as they did
without them, a far figure is drawn with fewer triangles where it stood, a figure out of view
costs nothing and changes nothing."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np
import pytest
from numpy.typing import NDArray

from studio.core.time import TimeExpr
from studio.engine.evaluate import Evaluator
from studio.model.content import AnimationContent
from studio.model.kinds import TrackKind
from studio.model.project import Character, Clip, Project, character_tracks
from studio.preview import lod
from studio.preview.camera import CameraView, orbit_camera
from studio.preview.renderer import PreviewUnavailable, Renderer, headless_context
from studio.preview.scene import Scene, SceneBuilder

W, H = 640, 360
Image = NDArray[np.uint8]
STILL_FLOOR = (0.0, 0.0, -0.5)
"""Where a figure 0.4 s into its walk keeps the floor where it is without it (the floor is
centred on the figure, on whole metres), so that the figure alone changes the picture."""


@pytest.fixture(scope="module")
def renderers() -> Iterator[tuple[Renderer, Renderer]]:
    """(with LOD and culling, without): MSAA ×4, as the preview draws."""
    try:
        ctx = headless_context()
    except PreviewUnavailable as e:
        pytest.skip(f"no off-screen OpenGL here: {e}")
    pair = (Renderer(ctx, W, H, lod=True), Renderer(ctx, W, H, lod=False))
    yield pair
    for r in pair:
        r.release()


def _scene(places: list[tuple[float, float, float]], t: float = 1.3) -> Scene:
    """Characters walking (and the first waving) at `places`, framed by the director."""
    p = Project()
    for i, place in enumerate(places):
        cid = f"c{i}"
        p.insert_character(i, Character(cid, cid, position=place), character_tracks(cid))
        body = {
            t.channel.value: t for t in p.tracks_of(cid) if t.kind is TrackKind.BODY and t.channel
        }
        body["lower_body"].clips.append(
            Clip(f"{cid}_w", TimeExpr.at(0.0), AnimationContent("walk"), 1.2, 2)
        )
        if i == 0:
            body["right_arm"].clips.append(
                Clip("wave", TimeExpr.at(0.5), AnimationContent("wave"), 1.5)
            )
    return SceneBuilder(Evaluator(p), W / H).at(t)  # fmt: skip


def _mask(r: Renderer, scene: Scene, camera: CameraView | None = None) -> NDArray[np.bool_]:
    """Pixels the characters change (the frame drawn without them); the renderer's last frame
    is the one with them."""
    empty = dataclasses.replace(scene, characters=())
    without = r.render(empty, camera or scene.camera).astype(int)
    with_cast = r.render(scene, camera).astype(int)
    mask: NDArray[np.bool_] = np.abs(with_cast - without).sum(axis=2) > 24
    return mask


def _figure_triangles(r: Renderer, scene: Scene, camera: CameraView) -> int:
    """How many triangles the characters add to the frame."""
    r.render(dataclasses.replace(scene, characters=()), camera)
    empty = r.triangles
    r.render(scene, camera)
    return r.triangles - empty


def _box(mask: NDArray[np.bool_]) -> tuple[int, int, int, int]:
    ys, xs = np.nonzero(mask)
    return int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())


@pytest.mark.parametrize("count", [1, 3])
def test_near_figures_look_as_they_did_without_lod(
    renderers: tuple[Renderer, Renderer], count: int
) -> None:
    scene = _scene([(1.2 * (i - (count - 1) / 2), 0.0, 0.0) for i in range(count)])
    fast, full = renderers
    a = fast.render(scene).astype(int)
    b = full.render(scene).astype(int)
    assert all(d is not None and d.full for d in fast.details)
    # Back faces are culled; only a few silhouette samples may differ, by little.
    changed = np.abs(a - b).sum(axis=2) > 0
    assert changed.mean() < 2e-4, changed.sum()
    assert np.abs(a - b).max() < 128


def test_a_far_figure_is_drawn_coarser_where_it_stood(
    renderers: tuple[Renderer, Renderer],
) -> None:
    scene = _scene([STILL_FLOOR], 0.4)
    chest = scene.characters[0].joint("vl5")
    camera = orbit_camera((float(chest[0]), float(chest[1]), float(chest[2])), 0.3, 0.1, 22.0)
    fast, full = renderers
    far_lod = _mask(fast, scene, camera)
    detail = fast.details[0]
    assert detail is not None and not detail.full
    assert detail.face_cell_m > 0  # a coarser face
    far_whole = _mask(full, scene, camera)
    few, many = (_figure_triangles(r, scene, camera) for r in renderers)
    assert few < 0.4 * many, (few, many)
    # Where it stands and how big it is stay: the silhouettes' boxes within a pixel or two,
    # and nearly every pixel of one in the other.
    assert far_whole.sum() > 150
    box_a, box_b = _box(far_lod), _box(far_whole)
    assert max(abs(p - q) for p, q in zip(box_a, box_b, strict=True)) <= 2, (box_a, box_b)
    overlap = (far_lod & far_whole).sum() / (far_lod | far_whole).sum()
    assert overlap > 0.85, overlap
    assert abs(int(far_lod.sum()) - int(far_whole.sum())) < 0.1 * far_whole.sum()


def test_a_figure_out_of_view_is_not_drawn(renderers: tuple[Renderer, Renderer]) -> None:
    scene = _scene([(0.0, 0.0, 0.0), (12.0, 0.0, 0.0)])
    me = scene.characters[0].joint("vl5")
    # Looking at the first figure from its right (+X of it stands the other, behind the camera).
    camera = orbit_camera((float(me[0]), float(me[1]), float(me[2])), np.pi / 2, 0.05, 4.0)
    fast, full = renderers
    a = fast.render(scene, camera).astype(int)
    b = full.render(scene, camera).astype(int)
    assert fast.details[1] is None and fast.details[0] is not None
    # Without culling the figure out of view costs as many triangles as the one in view.
    few, many = (_figure_triangles(r, scene, camera) for r in renderers)
    assert few <= 0.55 * many, (few, many)
    changed = np.abs(a - b).sum(axis=2) > 0
    assert changed.mean() < 2e-4, changed.sum()


def test_a_figure_half_out_of_the_picture_is_still_drawn(
    renderers: tuple[Renderer, Renderer],
) -> None:
    scene = _scene([STILL_FLOOR], 0.4)
    head = scene.characters[0].joint("skullbase")
    # The camera looks beside the figure: the frame's left edge cuts it down the middle.
    camera = orbit_camera((float(head[0]) + 1.85, 1.0, float(head[2])), 0.0, 0.0, 2.5)
    fast, full = renderers
    seen = _mask(fast, scene, camera)
    assert fast.details[0] is not None
    assert seen.sum() > 200 and seen[:, 0].any() and not seen[:, W // 4 :].any()
    assert (seen != _mask(full, scene, camera)).mean() < 2e-4


def test_smaller_figures_get_coarser_segments_and_lose_fingers_last() -> None:
    from studio.engine.humanoid import Skeleton
    from studio.preview import geometry as geo

    table = geo.segment_table(Skeleton.standard(2), geo.SHIRTS[0])
    drawn = {
        px: lod.segment_meshes(table, lod.FigureDetail(False, px, 0.0))
        for px in (200.0, 60.0, 15.0)
    }
    triangles = {
        px: sum(len(geo.unit_meshes()[geo.MeshKind(int(k))][1]) // 3 for k in m if k >= 0)
        for px, m in drawn.items()
    }
    assert triangles[200.0] > triangles[60.0] > triangles[15.0]
    fingers = table.kinds == geo.MeshKind.SMALL_CAPSULE
    assert (drawn[60.0][fingers] >= 0).all()  # 1.3 px wide: still drawn
    assert (drawn[15.0][fingers] == lod.NOT_DRAWN).all()  # a third of a pixel: left out
    assert (drawn[15.0][~fingers] >= 0).all()  # the rest of the body always is
    whole = lod.segment_meshes(table, lod.FigureDetail(True, 15.0, 0.0))
    assert np.array_equal(whole, table.kinds)
