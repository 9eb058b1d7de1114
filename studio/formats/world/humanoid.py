"""The humanoids: each character's body sampled on the frame grid (joint rotations, root
translation) with its face, as keys the writers print."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from studio.engine.evaluate import Evaluator
from studio.formats.world.face import face_morph
from studio.formats.world.records import Float, HumanoidWorld, reduced, reduced_each
from studio.model.project import Character, Project

CHUNK_FRAMES = 300
"""Frames evaluated at once: a window of a long project has few clips playing."""


def humanoid_world(
    ev: Evaluator, character: Character, times: Float, prefix: str, project: Project
) -> HumanoidWorld:
    """One character's joint rotations, root translation and face, keyed on `times`."""
    kept, rot, root = sparse_pose(ev, character.id, times)
    # Between the kept frames the pose does not change, so reducing the kept frames gives the
    # keys reducing every frame would.
    rotations = dict(enumerate(reduced_each(times[kept], rot, 5)))
    translation = reduced(times[kept], root)
    face = face_morph(ev, character, float(times[-1]), project.settings.viseme_set)
    skeleton = ev.plans[character.id].skeleton
    return HumanoidWorld(
        character, prefix, skeleton, rotations, translation, face, root[_filled(kept, len(times))]
    )


def _busy(ev: Evaluator, character_id: str, times: Float) -> NDArray[np.bool_]:
    """The frames where some clip moves the character (outside them it holds still: a held
    posture, a finished turn and travel stay as they were)."""
    busy = np.zeros(len(times), bool)
    for p in ev.plans[character_id].clips:
        for start_s, end_s in p.moving_spans():
            lo = np.searchsorted(times, start_s - 1e-6, side="left")
            hi = np.searchsorted(times, end_s + 1e-6, side="right")
            busy[lo:hi] = True
    return busy


def _filled(kept: NDArray[np.int64], frames: int) -> NDArray[np.int64]:
    """For every frame, the index among `kept` of the last kept frame at or before it."""
    return np.searchsorted(kept, np.arange(frames), side="right") - 1


def sparse_pose(
    ev: Evaluator, character_id: str, times: Float
) -> tuple[NDArray[np.int64], Float, Float]:
    """The frames worth sampling (K,) (every frame a clip plays, and the first and last of each
    still stretch), and the local rotations (K, J, 4) and root translation (K, 3) there."""
    busy = _busy(ev, character_id, times)
    kept = np.flatnonzero(busy | _run_edges(~busy))
    # Runs of busy frames in windows (a window has few clips playing), then the still ones.
    pieces = np.split(kept, np.flatnonzero(np.diff(kept) > 1) + 1)
    batches = [r[i : i + CHUNK_FRAMES] for r in pieces if busy[r].any()
               for i in range(0, len(r), CHUNK_FRAMES)]  # fmt: skip
    stills = [r for r in pieces if not busy[r].any()]
    if stills:
        batches.append(np.concatenate(stills))  # the rest pose: one evaluation for them all
    joints = len(ev.plans[character_id].skeleton)
    rotations, roots = np.empty((len(kept), joints, 4)), np.empty((len(kept), 3))
    for frames in batches:
        pose = ev.pose(character_id, times[frames])
        at = np.searchsorted(kept, frames)
        rotations[at], roots[at] = pose.rotations, pose.root_translation
    return kept, rotations, roots


def _run_edges(still: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The first and last frame of each run of still frames (and the first and last frame)."""
    edges = np.zeros(len(still), bool)
    if len(still):
        edges[0] = edges[-1] = True
        edges[1:] |= still[1:] & ~still[:-1]
        edges[:-1] |= still[:-1] & ~still[1:]
    return edges


def sampled_pose(ev: Evaluator, character_id: str, times: Float) -> tuple[Float, Float]:
    """Local rotations (F, J, 4) and root translation (F, 3) at every one of `times`."""
    kept, rotations, roots = sparse_pose(ev, character_id, times)
    fill = _filled(kept, len(times))
    return rotations[fill], roots[fill]
