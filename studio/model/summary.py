"""The project summary of `studio info`: the JSON object of SPEC.md, and a text rendering of it."""

from __future__ import annotations

from typing import Any

from studio.model.content import (
    AnimationContent,
    CameraShotContent,
    GestureContent,
    LightContent,
    MusicContent,
    SpeechContent,
)
from studio.model.kinds import TrackKind
from studio.model.project import Clip, ExpressionKey, Project, Track, VisemeKey
from studio.model.schedule import Schedule, TimingProblem

Json = dict[str, Any]


def _r(x: float) -> float:
    """Times and values rounded to microseconds, so the JSON reads cleanly."""
    return round(x, 6)


def _content_fields(clip: Clip) -> Json:
    c = clip.content
    if isinstance(c, AnimationContent):
        return {"speed": c.speed, "weight": c.weight, "priority": c.priority}
    if isinstance(c, SpeechContent):
        return {"text": clip.name, "audio": c.audio}
    if isinstance(c, GestureContent):
        return {
            "handedness": c.handedness.value,
            "coords": c.coords.value,
            "hand_shapes": [k.shape for k in c.hand_shapes],
        }
    if isinstance(c, CameraShotContent):
        return {
            "target": c.target,
            "shot": c.shot.value,
            "angle": c.angle.value,
            "rule": c.rule,
            "pinned": c.pinned,
        }
    if isinstance(c, LightContent):
        return {"role": c.role.value, "color": list(c.color), "intensity": c.intensity}
    if isinstance(c, MusicContent):
        return {"piece": c.piece, "valence": c.valence.value, "tempo_bpm": c.tempo_bpm}
    raise TypeError(f"unknown clip content {type(c).__name__}")


def _clip_json(clip: Clip, schedule: Schedule) -> Json:
    span = schedule.clip_ranges.get(clip.id)
    out: Json = {
        "id": clip.id,
        "name": clip.name,
        "start": _r(span.start_s) if span else None,
        "end": _r(span.end_s) if span else None,
        "loops": clip.loops,
        "time": str(clip.start),
    }
    if clip.time_id:
        out["time_id"] = clip.time_id
    out.update(_content_fields(clip))
    if isinstance(clip.content, SpeechContent):
        out["words"] = [
            {"text": w.text, "start": _r(w.start_s), "end": _r(w.end_s)}
            for w in schedule.words.get(clip.id, [])
        ]
        out["marks"] = {k: _r(v) for k, v in schedule.marks.get(clip.id, {}).items()}
    return out


def _key_json(track: Track, index: int, schedule: Schedule) -> Json:
    key = track.keys[index]
    t = schedule.key_times.get((track.id, index))
    out: Json = {"time": _r(t) if t is not None else None, "time_expr": str(key.time)}
    if isinstance(key, VisemeKey):
        out["viseme"] = key.viseme
    elif isinstance(key, ExpressionKey):
        out["expression"] = key.expression.value
    else:
        out["emotion"] = key.emotion.value
        out["intensity"] = key.intensity
        out["interpolation"] = key.interpolation.value
        return out
    out["weight"] = key.weight
    out["interpolation"] = key.interpolation.value
    return out


def _track_json(track: Track, schedule: Schedule) -> Json:
    out: Json = {"id": track.id, "kind": track.kind.value, "character": track.character_id}
    if track.kind is TrackKind.BODY and track.channel is not None:
        out["channel"] = track.channel.value
    if track.kind.holds_keys:
        out["keys"] = [_key_json(track, i, schedule) for i in range(len(track.keys))]
    else:
        out["clips"] = [_clip_json(c, schedule) for c in track.clips]
    return out


def _warning_text(w: TimingProblem) -> str:
    return w.message


def summarize(
    project: Project,
    schedule: Schedule,
    extra_warnings: list[str] | None = None,
    conflicts: list[Json] | None = None,
) -> Json:
    """The `studio info --json` object for `project` (SPEC.md); `conflicts` come from the
    engine's registration table, which this layer cannot see."""
    return {
        "title": project.title,
        "duration": _r(schedule.duration_s),
        "clock_origin": _r(schedule.origin_s),
        "characters": [
            {"id": c.id, "name": c.name, "loa": c.loa, "scale": c.scale} for c in project.characters
        ],
        "props": [
            {
                "id": p.id,
                "kind": p.kind,
                "class": p.prop_class.value,
                "name": p.name,
                "position": [_r(v) for v in p.position],
                "heading": _r(p.heading_deg),
            }
            for p in project.props
        ],
        "tracks": [_track_json(t, schedule) for t in project.tracks],
        "relations": [
            {"a": r.a, "b": r.b, "relation": r.relation.value} for r in project.relations
        ],
        "time_ids": {k: _r(v) for k, v in sorted(schedule.time_ids.items())},
        "conflicts": conflicts or [],
        "warnings": [*(extra_warnings or []), *(_warning_text(w) for w in schedule.warnings)],
    }


def _prop_text(prop: Json) -> str:
    """`cup1 (cup) at (0, 0, 0.6) facing 180°`: where a prop stands before anyone moves it."""
    where = ", ".join(f"{round(v, 3):g}" for v in prop["position"])
    return f"{prop['id']} ({prop['kind']}) at ({where}) facing {prop['heading']:g}°"


def summary_text(info: Json) -> str:
    """A short human-readable rendering of `summarize`'s object."""
    lines = [f"{info['title']}: {info['duration']:.2f} s"]
    if info["clock_origin"]:
        lines.append(f"  clock starts at document time {info['clock_origin']} s")
    names = ", ".join(f"{c['name']} ({c['id']})" for c in info["characters"]) or "none"
    lines.append(f"  characters: {names}")
    if info["props"]:
        lines.append("  props: " + ", ".join(_prop_text(p) for p in info["props"]))
    for t in info["tracks"]:
        items = t.get("clips", t.get("keys", []))
        if not items:
            continue
        lines.append(f"  {t['id']} [{t['kind']}]")
        for item in items:
            if "clips" in t:
                lines.append(
                    f"    {item['id']:<6} {item['start']:>8.3f} - {item['end']:>8.3f}"
                    f"  {item['name']}" + (f" x{item['loops']}" if item["loops"] != 1 else "")
                )
            else:
                what = item.get("viseme") or item.get("expression") or item.get("emotion")
                amount = item.get("weight", item.get("intensity"))
                lines.append(f"    key {item['time']:>8.3f}  {what} {amount}")
    for r in info["relations"]:
        lines.append(f"  relation: {r['a']} {r['relation']} {r['b']}")
    for c in info["conflicts"]:
        lines.append(f"  conflict: {c['a']} and {c['b']} both hold {', '.join(c['joints'])}")
    lines.extend(f"  warning: {w}" for w in info["warnings"])
    return "\n".join(lines)
