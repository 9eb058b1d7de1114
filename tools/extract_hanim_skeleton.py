"""Extract the studio's H-Anim LOA1/LOA2 skeleton data from the H-Anim reference figures.

Reads (from /work/shared/reference/hanim, or the folder given as the first argument):

- HAnim1SpecificationLOA3Invisible.x3d: every joint centre and site position, in metres (Y up,
  the figure faces +Z, +X is its left); "copyright=none, usageRestrictions=none".
- HAnimHierarchyWeb3d-19774-V2.0.md: the LOA-2 table (ISO/IEC 19774 V2.0 Figure 4.11), which
  says which joints LOA1 and LOA2 have and how they nest, in HAnim 2.0 names.
- DiamondManLOA_1.x3d, DiamondManLOA_2.x3d: cross-checked, and their differences recorded.

Writes studio/data/hanim_skeleton.json (or the path given as the second argument). Run it
again only when the reference files change; the output is committed.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path
from typing import Any

from lxml import etree

REFERENCE = Path("/work/shared/reference/hanim")
OUTPUT = Path(__file__).resolve().parents[1] / "studio" / "data" / "hanim_skeleton.json"

# H-Anim 1.1 name stems (after "l_"/"r_") renamed in HAnim 2.0. The leg joints map by their
# place in the LOA-2 chain talocrural > tarsometatarsal > metatarsophalangeal >
# tarsal_interphalangeal; the LOA-2 table writes the last two without the "_1" the LOA-4 table
# gives them, and so does the studio.
_SIDED_2_0 = {
    "ankle": "talocrural",
    "subtalar": "tarsometatarsal",
    "midtarsal": "metatarsophalangeal",
    "metatarsal": "tarsal_interphalangeal",
    "wrist": "radiocarpal",
    "thumb1": "carpometacarpal_1",
    "thumb2": "metacarpophalangeal_1",
    "thumb3": "carpal_interphalangeal_1",
}
_FINGER_DIGIT = {"index": 2, "middle": 3, "ring": 4, "pinky": 5}
_PHALANX_JOINT = (
    "carpometacarpal",
    "metacarpophalangeal",
    "carpal_proximal_interphalangeal",
    "carpal_distal_interphalangeal",
)


def name_2_0(name_1_1: str) -> str:
    """The HAnim 2.0 (ISO/IEC 19774) name of an H-Anim 1.1 joint name."""
    if name_1_1 in ("HumanoidRoot", "humanoid_root"):
        return "humanoid_root"
    side, _, stem = name_1_1.partition("_")
    if side not in ("l", "r") or not stem:
        return name_1_1
    if stem in _SIDED_2_0:
        return f"{side}_{_SIDED_2_0[stem]}"
    finger = re.fullmatch(r"(index|middle|ring|pinky)([0-3])", stem)
    if finger:
        digit = _FINGER_DIGIT[finger.group(1)]
        return f"{side}_{_PHALANX_JOINT[int(finger.group(2))]}_{digit}"
    return name_1_1


def region(name: str) -> str:
    """The body region a joint moves, in the studio's words (for channels and selection)."""
    if name in ("HumanoidRoot", "sacroiliac"):
        return "pelvis"
    if name == "skullbase":
        return "head"
    if name.startswith("vc"):
        return "neck"
    if name.startswith(("vl", "vt")):
        return "spine"
    side = {"l": "left", "r": "right"}[name[0]]
    stem = name[2:]
    if stem in ("hip", "knee", "ankle", "subtalar", "midtarsal", "metatarsal"):
        return f"{side}_leg"
    if re.fullmatch(r"(thumb|index|middle|ring|pinky)\d", stem):
        return f"{side}_hand"
    return f"{side}_arm"


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.replace(",", " ").split()]


def read_figure(path: Path) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Joints (pre-order, with parent and centre) and sites (with parent joint) of an x3d figure."""
    root = etree.parse(str(path)).getroot()
    joints: list[dict[str, Any]] = []
    sites: list[dict[str, Any]] = []

    def walk(element: Any, parent: str | None) -> None:
        for child in element:
            if not isinstance(child.tag, str) or child.get("USE"):
                continue
            if child.tag == "HAnimJoint":
                if child.get("translation") or child.get("rotation"):
                    raise SystemExit(f"{path}: joint {child.get('name')} is not at rest")
                name = "HumanoidRoot" if child.get("name") == "humanoid_root" else child.get("name")
                center = _floats(child.get("center", "0 0 0"))
                joints.append({"name": name, "parent": parent, "center": center})
                walk(child, name)
            elif child.tag == "HAnimSite":
                position = _floats(child.get("translation", "0 0 0"))
                sites.append({"name": child.get("name"), "parent": parent, "position": position})
            else:
                walk(child, parent)

    humanoid = root.find(".//HAnimHumanoid")
    if humanoid is None:
        raise SystemExit(f"{path}: no HAnimHumanoid")
    walk(humanoid, None)
    return joints, sites


def read_loa2_table(path: Path) -> dict[str, tuple[int, str | None]]:
    """HAnim 2.0 joint name -> (LOA, parent's 2.0 name) from the LOA-2 hierarchy table."""
    text = path.read_text(encoding="utf-8", errors="replace")
    section = text.split("## 4.9.6.2 LOA-2 hierarchy", 1)[1].split("## 4.9.6.3", 1)[0]
    table: dict[str, tuple[int, str | None]] = {}
    stack: list[tuple[int, str]] = []  # (column, name) of the open ancestors
    for line in section.splitlines():
        match = re.search(r"\[LOA-(\d)\] (\w+) :", line)
        if not match:
            continue
        column = match.start()
        while stack and stack[-1][0] >= column:
            stack.pop()
        parent = stack[-1][1] if stack else None
        table[match.group(2)] = (max(1, int(match.group(1))), parent)
        stack.append((column, match.group(2)))
    return table


def _nearest_kept(name: str | None, parent_of: dict[str, str | None], kept: set[str]) -> str | None:
    while name is not None and name not in kept:
        name = parent_of[name]
    return name


def build(reference: Path) -> dict[str, Any]:
    """The data document: LOA2 joints (with LOA1 marked) and the figure's feature-point sites."""
    figure_joints, figure_sites = read_figure(reference / "HAnim1SpecificationLOA3Invisible.x3d")
    table = read_loa2_table(reference / "HAnimHierarchyWeb3d-19774-V2.0.md")
    parent_of = {j["name"]: j["parent"] for j in figure_joints}
    loa2 = [j for j in figure_joints if name_2_0(j["name"]) in table]
    kept = {j["name"] for j in loa2}
    missing = set(table) - {name_2_0(n) for n in kept}
    if missing:
        raise SystemExit(f"LOA-2 table joints not in the figure: {sorted(missing)}")
    joints = []
    for joint in loa2:
        parent = _nearest_kept(joint["parent"], parent_of, kept)
        loa, table_parent = table[name_2_0(joint["name"])]
        if (name_2_0(parent) if parent else None) != table_parent:
            raise SystemExit(f"{joint['name']}: figure parent {parent}, table {table_parent}")
        joints.append(
            {
                "name": joint["name"],
                "name_2_0": name_2_0(joint["name"]),
                "parent": parent,
                "center": joint["center"],
                "loa": loa,
                "region": region(joint["name"]),
            }
        )
    sites = []
    for site in figure_sites:
        if site["name"].endswith("_view"):  # viewpoint mounts, not body feature points
            continue
        entry = {"name": site["name"], "parent": _nearest_kept(site["parent"], parent_of, kept)}
        if entry["parent"] != site["parent"]:
            entry["figure_parent"] = site["parent"]
        entry["position"] = site["position"]
        sites.append(entry)
    return {
        "schema_version": 1,
        "description": "H-Anim LOA1/LOA2 joints (H-Anim 1.1 names, HAnim 2.0 names) and sites",
        "units": "metres; Y up, the figure faces +Z, +X is its left",
        "source": "HAnim1SpecificationLOA3Invisible.x3d (copyright=none, usageRestrictions=none); "
        "LOA levels and nesting from ISO/IEC 19774 V2.0 Figure 4.11",
        "height_m": max(s["position"][1] for s in sites),
        "joints": joints,
        "sites": sites,
        "notes": diamondman_notes(reference, joints),
    }


def diamondman_notes(reference: Path, joints: list[dict[str, Any]]) -> list[str]:
    """How the DiamondMan LOA figures differ from the standard's LOA lists (for the record)."""
    notes = []
    for loa in (1, 2):
        figure, _ = read_figure(reference / f"DiamondManLOA_{loa}.x3d")
        ours = {j["name"] for j in joints if j["loa"] <= loa}
        theirs = {j["name"] for j in figure}
        notes.append(
            f"DiamondManLOA_{loa}.x3d has {len(theirs)} joints, the standard LOA{loa} {len(ours)}; "
            f"only in DiamondMan: {sorted(theirs - ours)}; missing there: {sorted(ours - theirs)}"
        )
    return notes


def dump(document: dict[str, Any]) -> str:
    """JSON with one joint or site per line, so diffs of the data file stay readable."""
    head = {k: v for k, v in document.items() if k not in ("joints", "sites", "notes")}
    lines = ["{"]
    lines += [f"  {json.dumps(k)}: {json.dumps(v)}," for k, v in head.items()]
    for key in ("joints", "sites", "notes"):
        items = ",\n".join(f"    {json.dumps(item)}" for item in document[key])
        lines.append(f'  "{key}": [\n{items}\n  ]' + ("," if key != "notes" else ""))
    lines.append("}")
    return "\n".join(lines) + "\n"


def main(argv: list[str]) -> int:
    reference = Path(argv[1]) if len(argv) > 1 else REFERENCE
    output = Path(argv[2]) if len(argv) > 2 else OUTPUT
    document = build(reference)
    output.write_text(dump(document), encoding="utf-8")
    by_loa = [sum(1 for j in document["joints"] if j["loa"] <= loa) for loa in (1, 2)]
    print(f"{output}: LOA1 {by_loa[0]} joints, LOA2 {by_loa[1]}, {len(document['sites'])} sites")
    for note in document["notes"]:
        print(note)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
