"""A speaker's lip-sync as a MOHO switch file (.dat), as Papagayo-NG and Rhubarb write it.

The first line is "MohoSwitch1"; then one "FRAME MOUTH" line wherever the mouth changes, frames
counted from 1 at `fps` (24 by default), mouths named as Preston Blair's chart (AI E O U etc L
WQ MBP FV rest), from the synthesised phonemes of each of the character's speech clips.
"""

from __future__ import annotations

from studio.core.errors import UsageError
from studio.face.visemes import PRESTON_BLAIR
from studio.model.content import SpeechContent
from studio.model.project import Project
from studio.model.schedule import Schedule
from studio.speech.project_speech import ProjectSpeech

MOHO_FPS = 24.0


def mouth_cues(
    project: Project, speech: ProjectSpeech, schedule: Schedule, character: str | None = None
) -> list[tuple[float, str]]:
    """(project time in seconds, Preston Blair mouth) at each phoneme of the speaker's lines."""
    speaker = character
    cues: list[tuple[float, str]] = [(0.0, "rest")]
    for track, clip in project.clips():
        if not isinstance(clip.content, SpeechContent) or clip.id not in speech.results:
            continue
        if speaker is None:
            speaker = track.character_id
        span = schedule.clip_ranges.get(clip.id)
        if track.character_id != speaker or span is None:
            continue
        timing = speech.results[clip.id].timing
        for p in timing.phonemes:
            cues.append((span.start_s + p.start_s, PRESTON_BLAIR.viseme_of(p.text) or "rest"))
        cues.append((span.start_s + timing.duration_s, "rest"))
    if character is not None and not any(c.id == character for c in project.characters):
        raise UsageError(f"no character '{character}' to export the lip-sync of")
    return sorted(cues, key=lambda c: c[0])


def moho_switch_bytes(
    project: Project,
    speech: ProjectSpeech,
    schedule: Schedule,
    character: str | None = None,
    fps: float = MOHO_FPS,
) -> bytes:
    """The MOHO switch file of one character's speech (the first speaker's by default)."""
    frames: dict[int, str] = {}
    for t, mouth in mouth_cues(project, speech, schedule, character):
        frames[round(t * fps) + 1] = mouth
    lines = ["MohoSwitch1"]
    last = None
    for frame in sorted(frames):
        if frames[frame] != last:
            lines.append(f"{frame} {frames[frame]}")
            last = frames[frame]
    return ("\n".join(lines) + "\n").encode("ascii")
