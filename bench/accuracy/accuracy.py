#!/usr/bin/env python3
"""Aggregates the accuracy benchmark (standard library only).

  accuracy.py report RESULTS_DIR SCENES [--subset] [--command CMD] [--provenance TEXT]
                     [--markdown OUT] [--summary OUT]
      reads RESULTS_DIR/<scene>/eval.json (and seconds, status) for every scene of the list and
      writes the markdown section and a JSON summary with one row per scene and a total row.
  accuracy.py update BENCHMARKS_MD SECTION_MD
      replaces the "## Accuracy" section of BENCHMARKS_MD (up to the next "## " heading) with the
      section, creating the file or appending the section when it is absent.
  accuracy.py check SUMMARY_JSON THRESHOLDS
      exits 1 when a total figure is on the wrong side of its threshold.
  accuracy.py perturb GT_JSON OUT_JSON [--shift DX,DY] [--scale S] [--drop-room]
      a perturbed copy of a ground truth, to exercise the scorer without `floorscan plan`.
"""
import json
import os
import sys
import textwrap


def read_scenes(path, subset_only):
    scenes = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            name, subset, args = (part.strip() for part in line.split("|", 2))
            if subset_only and subset != "yes":
                continue
            scenes.append((name, args))
    return scenes


def at_tolerance(entries, tolerance):
    for e in entries:
        if abs(e["tolerance_m"] - tolerance) < 1e-9:
            return e
    raise KeyError(f"no entry at {tolerance} m")


def f1(tp, predicted, truth):
    p = tp / predicted if predicted else 1.0
    r = tp / truth if truth else 1.0
    return 2 * p * r / (p + r) if p + r > 0 else 0.0


def scene_row(results_dir, name):
    folder = os.path.join(results_dir, name)
    status_path = os.path.join(folder, "status")
    status = open(status_path).read().strip() if os.path.exists(status_path) else "missing"
    seconds_path = os.path.join(folder, "seconds")
    seconds = float(open(seconds_path).read()) if os.path.exists(seconds_path) else 0.0
    eval_path = os.path.join(folder, "eval.json")
    row = {"scene": name, "status": status, "seconds": seconds}
    if not os.path.exists(eval_path):
        row["status"] = status if status != "ok" else "no eval.json"
        return row, None
    o = json.load(open(eval_path))["overall"]
    corners = at_tolerance(o["corners"], 0.10)
    ends = at_tolerance(o["wall_endpoints"], 0.10)
    row.update({
        "room_f1": o["rooms"]["f1"],
        "matched_rooms": o["width_error"]["count"],
        "width_error_mean": o["width_error"]["mean"],
        "width_error_max": o["width_error"]["max"],
        "length_error_mean": o["length_error"]["mean"],
        "length_error_max": o["length_error"]["max"],
        "corner_f1_10cm": corners["f1"],
        "wall_endpoint_f1_10cm": ends["f1"],
        "door_recall": o["doors"]["recall"],
        "door_precision": o["doors"]["precision"],
        "doors": o["doors"]["ground_truth"],
        "doors_predicted": o["doors"]["predicted"],
        "window_recall": o["windows"]["recall"],
        "window_precision": o["windows"]["precision"],
        "windows": o["windows"]["ground_truth"],
        "windows_predicted": o["windows"]["predicted"],
        "spurious_short_walls": o["walls"]["spurious_short"],
    })
    return row, o


def total_row(overalls, rows):
    """Pools the counts of every scene (micro average), so big scenes weigh more than small."""
    rooms = [0, 0, 0]
    corners = [0, 0, 0]
    ends = [0, 0, 0]
    doors = [0, 0, 0]
    windows = [0, 0, 0]
    stats = {k: [0, 0.0, 0.0] for k in ("width_error", "length_error")}
    spurious = 0
    for o in overalls:
        for acc, src in ((rooms, o["rooms"]), (corners, at_tolerance(o["corners"], 0.10)),
                         (ends, at_tolerance(o["wall_endpoints"], 0.10))):
            acc[0] += src["tp"]
            acc[1] += src["predicted"]
            acc[2] += src["ground_truth"]
        for acc, src in ((doors, o["doors"]), (windows, o["windows"])):
            acc[0] += src["tp"]
            acc[1] += src["ground_truth"]
            acc[2] += src["predicted"]
        for k, acc in stats.items():
            acc[0] += o[k]["count"]
            acc[1] += o[k]["mean"] * o[k]["count"]
            acc[2] = max(acc[2], o[k]["max"])
        spurious += o["walls"]["spurious_short"]
    failed = sum(1 for r in rows if r["status"] != "ok")
    return {
        "scene": "total",
        "status": "ok" if failed == 0 else f"{failed} failed",
        "seconds": sum(r["seconds"] for r in rows),
        "room_f1": f1(*rooms),
        "matched_rooms": stats["width_error"][0],
        "width_error_mean": stats["width_error"][1] / max(1, stats["width_error"][0]),
        "width_error_max": stats["width_error"][2],
        "length_error_mean": stats["length_error"][1] / max(1, stats["length_error"][0]),
        "length_error_max": stats["length_error"][2],
        "corner_f1_10cm": f1(*corners),
        "wall_endpoint_f1_10cm": f1(*ends),
        "door_recall": doors[0] / doors[1] if doors[1] else 1.0,
        "door_precision": doors[0] / doors[2] if doors[2] else 1.0,
        "doors": doors[1],
        "doors_predicted": doors[2],
        "window_recall": windows[0] / windows[1] if windows[1] else 1.0,
        "window_precision": windows[0] / windows[2] if windows[2] else 1.0,
        "windows": windows[1],
        "windows_predicted": windows[2],
        "spurious_short_walls": spurious,
    }


def markdown(rows, total, command, subset, provenance):
    def pct(v):
        return f"{100 * v:.2f}"

    def prose(text):
        return textwrap.fill(text, width=100, break_on_hyphens=False, break_long_words=False)

    lines = ["## Accuracy", ""]
    lines.append(prose(
        "`floorscan simulate` + `floorscan plan` + `floorscan eval` over "
        + ("the 3-scene regression subset" if subset else f"{len(rows)} generated scenes")
        + " (bench/accuracy/scenes.txt). Reproduce with:"))
    lines += ["", f"    {command}", ""]
    if provenance:
        lines += [prose(provenance), ""]
    lines.append(prose(
        "Room F1 at IoU >= 0.5; width/length: relative error of matched rooms, mean / max in %; "
        "corners and wall end points: F1 within 10 cm (one-to-one matching); doors, windows: "
        "precision / recall (centre within 0.3 m); short: plan walls < 0.3 m matching no GT wall; s: seconds of "
        "`floorscan plan`. The total pools the counts of all scenes. Metrics: docs/eval.md."))
    lines.append("")
    lines.append("| scene | room F1 | width err % | length err % | corner F1@10cm | "
                 "wall end F1@10cm | doors P / R | windows P / R | short walls | s |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows + [total]:
        name = f"**{r['scene']}**" if r is total else r["scene"]
        if "room_f1" not in r:
            lines.append(f"| {name} | {r['status']} | | | | | | | | {r['seconds']:.1f} |")
            continue
        def pr(kind):
            if not r[kind] and not r[kind + "_predicted"]:
                return "–"
            return f"{r[kind[:-1] + '_precision']:.2f} / {r[kind[:-1] + '_recall']:.2f}"
        doors, windows = pr("doors"), pr("windows")
        note = "" if r["status"] == "ok" else f" ({r['status']})"
        if r["matched_rooms"]:
            width = f"{pct(r['width_error_mean'])} / {pct(r['width_error_max'])}"
            length = f"{pct(r['length_error_mean'])} / {pct(r['length_error_max'])}"
        else:
            width = length = "–"
        lines.append(
            f"| {name}{note} | {r['room_f1']:.3f} | {width} | {length} | "
            f"{r['corner_f1_10cm']:.3f} | "
            f"{r['wall_endpoint_f1_10cm']:.3f} | {doors} | {windows} | {r['spurious_short_walls']} | "
            f"{r['seconds']:.1f} |")
    lines.append("")
    return "\n".join(lines)


def report(argv):
    results_dir, scenes_path = argv[0], argv[1]
    opts = {"--command": "bench/accuracy/run.sh", "--markdown": None, "--summary": None,
            "--provenance": ""}
    subset = "--subset" in argv
    rest = [a for a in argv[2:] if a != "--subset"]
    for i in range(0, len(rest) - 1, 2):
        opts[rest[i]] = rest[i + 1]
    rows, overalls = [], []
    for name, _ in read_scenes(scenes_path, subset):
        row, overall = scene_row(results_dir, name)
        rows.append(row)
        if overall is not None:
            overalls.append(overall)
    total = total_row(overalls, rows)
    text = markdown(rows, total, opts["--command"], subset, opts["--provenance"])
    if opts["--markdown"]:
        with open(opts["--markdown"], "w") as f:
            f.write(text)
    if opts["--summary"]:
        with open(opts["--summary"], "w") as f:
            json.dump({"scenes": rows, "total": total}, f, indent=2)
    print(text)


def update(argv):
    target, section_path = argv
    section = open(section_path).read().rstrip("\n") + "\n"
    lines = open(target).read().splitlines(keepends=True) if os.path.exists(target) else []
    start = next((i for i, l in enumerate(lines) if l.rstrip() == "## Accuracy"), None)
    if start is None:
        if not lines:
            lines = ["# Benchmarks\n"]
        if lines[-1].strip():
            lines.append("\n")
        lines.append(section)
    else:
        end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")),
                   len(lines))
        tail = lines[end:]
        lines = lines[:start] + [section] + (["\n"] if tail else []) + tail
    tmp = target + ".tmp"
    with open(tmp, "w") as f:
        f.write("".join(lines))
    os.replace(tmp, target)


def check(argv):
    summary = json.load(open(argv[0]))["total"]
    failed = 0
    for line in open(argv[1]):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        key, op, value = line.split()
        if key not in summary:
            print(f"regression: {key}: no figure (did every scene run?)")
            failed += 1
            continue
        actual, limit = float(summary[key]), float(value)
        ok = actual >= limit if op == ">=" else actual <= limit
        mark = "ok  " if ok else "FAIL"
        print(f"regression: {mark} {key} = {actual:.4f} (needs {op} {limit})")
        failed += 0 if ok else 1
    if summary.get("status") != "ok":
        print(f"regression: FAIL {summary.get('status')}")
        failed += 1
    return 1 if failed else 0


def perturb(argv):
    src, out = argv[0], argv[1]
    shift, scale, drop = (0.0, 0.0), 1.0, False
    rest = argv[2:]
    i = 0
    while i < len(rest):
        if rest[i] == "--shift":
            shift = tuple(float(v) for v in rest[i + 1].split(","))
            i += 2
        elif rest[i] == "--scale":
            scale = float(rest[i + 1])
            i += 2
        elif rest[i] == "--drop-room":
            drop = True
            i += 1
        else:
            raise SystemExit(f"perturb: unknown option {rest[i]}")
    j = json.load(open(src))

    def move(p):
        return [p[0] * scale + shift[0], p[1] * scale + shift[1]]

    for level in j["levels"]:
        if drop and level.get("rooms"):
            level["rooms"].pop()
        for room in level.get("rooms", []):
            room["polygon"] = [move(p) for p in room["polygon"]]
        for wall in level.get("walls", []):
            wall["start"], wall["end"] = move(wall["start"]), move(wall["end"])
        for opening in level.get("openings", []):
            opening["center"] = move(opening["center"])
    with open(out, "w") as f:
        json.dump(j, f)


def main():
    if len(sys.argv) < 2 or sys.argv[1] not in ("report", "update", "check", "perturb"):
        print(__doc__, file=sys.stderr)
        return 2
    command, argv = sys.argv[1], sys.argv[2:]
    if command == "report":
        report(argv)
    elif command == "update":
        update(argv)
    elif command == "check":
        return check(argv)
    else:
        perturb(argv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
