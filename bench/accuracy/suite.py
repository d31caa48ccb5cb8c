#!/usr/bin/env python3
"""The random accuracy suite and the per-scene guards (standard library only).

  suite.py generate --scenes N --seed S [--roomplan FILE...]
      prints a scene list ("name | floorscan simulate arguments", one a line) drawn from the
      master seed across layout families, sensors, up directions, units, formats and densities.
  suite.py report RESULTS_DIR SCENES [--command CMD] [--provenance TEXT] [--markdown OUT]
                  [--summary OUT]
      reads RESULTS_DIR/<scene>/{eval.json,status,seconds} and writes the "## Random suite"
      section: median / 5th percentile / worst per metric, failures by class, every failing scene
      with the arguments that reproduce it.
  suite.py check CHECKS KNOWN_FAILURES RESULTS_DIR SCENES [RESULTS_DIR SCENES...]
      the per-scene guard: every "scene | metric | op | value" line of CHECKS must hold, except
      the "scene metric" pairs listed in KNOWN_FAILURES (expected to fail; a listed check that
      passes is reported so that its line can go). Exit 1 on an unexpected failure.
  suite.py update BENCHMARKS_MD SECTION_MD
      replaces (or appends) the "## Random suite" section.
"""
import json
import math
import os
import random
import sys
import textwrap

FAMILIES = [("open-plan", 1), ("attic", 1), ("soffit", 1), ("built-ins", 1), ("angled", 1),
            ("hall", 1), ("offices", 1), ("stairs", 1), ("double-height", 1),
            ("single-room", 1), ("apartment", 2)]
SENSORS = [("kinect_v1", ""), ("kinect_v1", "--drift 1"), ("kinect_v2", ""),
           ("realsense_d435", ""), ("phone_lidar", ""), ("tls", ""), ("ideal", "")]
UPS = [("+z", 0.35), ("-z", 0.1), ("+y", 0.15), ("-y", 0.05), ("+x", 0.05), ("-x", 0.05),
       ("tilted", 0.25)]
UNITS = [("m", 0.6), ("cm", 0.2), ("mm", 0.2)]
FORMATS = [("ply", 0.3), ("pcd", 0.2), ("xyz", 0.15), ("voxels", 0.15), ("coarse-mesh", 0.15),
           ("coarse-mesh-obj", 0.05)]
UP_NAMES = {"+z": "zup", "-z": "zdown", "+y": "yup", "-y": "ydown", "+x": "xup", "-x": "xdown"}

# Failure classes, in the order that names a scene's first (most basic) failure.
CLASSES = [
    ("no_plan", "no plan at all"),
    ("up_axis", "up axis wrong"),
    ("mirror", "upside down / mirror"),
    ("units", "units wrong"),
    ("misplaced", "plan shifted from its own frame"),
    ("storey_lost", "storey lost"),
    ("merged", "rooms merged"),
    ("split", "room split"),
    ("not_covered", "floor not covered (< 90 %)"),
    ("overlap", "rooms overlap (> 0.01 m²)"),
    ("door_missed", "door missed"),
    ("dims_off", "dims off > 1.5 %"),
]


def weighted(rng, items):
    total = sum(w for _, w in items)
    x = rng.uniform(0, total)
    for value, w in items:
        x -= w
        if x <= 0:
            return value
    return items[-1][0]


def density(rng, index, count):
    """Log-uniform from 40 k to 3 M; one scene in 50 at 10 M."""
    if count >= 50 and index % 50 == 25:
        return 10_000_000
    points = math.exp(rng.uniform(math.log(40_000), math.log(3_000_000)))
    scale = 10 ** (len(str(int(points))) - 2)
    return int(round(points / scale) * scale)


def generate(argv):
    opts = {"--scenes": "200", "--seed": "1"}
    roomplan = []
    i = 0
    while i < len(argv):
        if argv[i] == "--roomplan":
            roomplan.append(argv[i + 1])
        else:
            opts[argv[i]] = argv[i + 1]
        i += 2
    count, master = int(opts["--scenes"]), int(opts["--seed"])
    rng = random.Random(master)
    families = list(FAMILIES) + [("roomplan", 1)] * bool(roomplan)
    print(f"# random suite: {count} scenes from master seed {master}")
    for index in range(count):
        family = weighted(rng, families)
        sensor, extra = rng.choice(SENSORS)
        up = weighted(rng, UPS)
        units = weighted(rng, UNITS)
        fmt = weighted(rng, FORMATS)
        points = density(rng, index, count)
        seed = rng.randrange(1, 100000)
        if up == "tilted":
            v = [rng.gauss(0, 1) for _ in range(3)]
            n = math.sqrt(sum(c * c for c in v)) or 1
            up = ",".join(f"{c / n:.3f}" for c in v)
        outliers = sensor != "ideal" and rng.random() < 0.2
        source = f"--family {family}"
        if family == "roomplan":
            source = f"--layout {rng.choice(roomplan)}"
        args = (f"{source} --seed {seed} --sensor {sensor} {extra} --up {up} --units {units} "
                f"--format {fmt} --points {points}" + (" --outliers 0.01" if outliers else ""))
        up_name = UP_NAMES.get(up, "tilt")
        drift = "-drift" if extra else ""
        name = (f"r{index:03d}-{family}-s{seed}-{sensor}{drift}-{up_name}-{units}-{fmt}-"
                f"{points // 1000}k")
        print(f"{name} | {' '.join(args.split())}")


def read_scenes(path):
    scenes = []
    for line in open(path):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        name, args = (part.strip() for part in line.split("|", 1))
        scenes.append((name, args))
    return scenes


def at_tolerance(entries, tolerance):
    for e in entries:
        if abs(e["tolerance_m"] - tolerance) < 1e-9:
            return e
    raise KeyError(f"no entry at {tolerance} m")


def scene_metrics(results_dir, name):
    """One row of figures for a scene; 'status' is 'ok' or what failed."""
    folder = os.path.join(results_dir, name)

    def text(file, default=""):
        path = os.path.join(folder, file)
        return open(path).read().strip() if os.path.exists(path) else default

    row = {"scene": name, "status": text("status", "missing"),
           "seconds": float(text("seconds", "0") or 0)}
    eval_path = os.path.join(folder, "eval.json")
    if not os.path.exists(eval_path):
        return row
    e = json.load(open(eval_path))
    o = e["overall"]
    floor = o.get("floor", {})
    matches = o.get("room_matches", [])
    row.update({
        "room_f1": o["rooms"]["f1"],
        "rooms_predicted": o["rooms"]["predicted"],
        "rooms_gt": o["rooms"]["ground_truth"],
        "width_errors": [m["width_error"] for m in matches],
        "length_errors": [m["length_error"] for m in matches],
        "width_error_max": max([m["width_error"] for m in matches], default=0.0),
        "length_error_max": max([m["length_error"] for m in matches], default=0.0),
        "coverage": floor.get("coverage", 0.0),
        "overlap_m2": floor.get("overlap_m2", 0.0),
        "overlap_share": floor.get("overlap_share", 0.0),
        "merging_rooms": floor.get("merging_rooms", 0),
        "split_rooms": floor.get("split_rooms", 0),
        "stair_rooms": floor.get("stair_rooms", 0),
        "corner_f1_10cm": at_tolerance(o["corners"], 0.10)["f1"],
        "doors_gt": o["doors"]["ground_truth"], "doors_tp": o["doors"]["tp"],
        "doors_predicted": o["doors"]["predicted"],
        "windows_gt": o["windows"]["ground_truth"], "windows_tp": o["windows"]["tp"],
        "windows_predicted": o["windows"]["predicted"],
        "up": e.get("up_direction", {}).get("verdict", "unknown"),
        "scale_ratio": e.get("up_direction", {}).get("scale_ratio", 1.0),
        # Shifted, not turned: a turned fit of symmetric rooms is no evidence, and with the up
        # wrong the plan is wrong anyway.
        "misplaced": bool((e.get("placement") or {}).get("misplaced", False))
        and (e.get("placement") or {}).get("rotation_deg", 180) < 3
        and e.get("up_direction", {}).get("verdict") == "right",
        "levels_gt": e["level_count"]["ground_truth"],
        "levels_matched": e["level_count"]["matched"],
    })
    row["doors_missed"] = row["doors_gt"] - row["doors_tp"]
    row["windows_missed"] = row["windows_gt"] - row["windows_tp"]
    row["levels_missed"] = row["levels_gt"] - row["levels_matched"]
    row["classes"] = failure_classes(row)
    return row


def failure_classes(r):
    if r["status"] != "ok" or (r["rooms_predicted"] == 0 and r["rooms_gt"] > 0):
        return ["no_plan"]
    out = []
    if r["up"] == "axis wrong":
        out.append("up_axis")
    if r["up"] in ("upside down", "mirrored"):
        out.append("mirror")
    if abs(r["scale_ratio"] - 1) > 0.01:
        out.append("units")
    if r["misplaced"]:
        out.append("misplaced")
    if r["levels_missed"] > 0:
        out.append("storey_lost")
    if r["merging_rooms"] > 0:
        out.append("merged")
    if r["split_rooms"] > 0:
        out.append("split")
    if r["coverage"] < 0.9:
        out.append("not_covered")
    if r["overlap_m2"] > 0.01:
        out.append("overlap")
    if r["doors_missed"] > 0:
        out.append("door_missed")
    if max(r["width_error_max"], r["length_error_max"]) > 0.015:
        out.append("dims_off")
    return out


def percentile(values, q):
    """Nearest rank: the smallest value with at least q % of the values at or below it."""
    if not values:
        return float("nan")
    v = sorted(values)
    k = max(0, min(len(v) - 1, math.ceil(q / 100 * len(v)) - 1))
    return v[k]


def ratio(num, den):
    return num / den if den else 1.0


def summary_rows(rows):
    """(metric, median, 5th percentile or 95th for errors, worst, pooled) rows."""
    scored = [r for r in rows if "room_f1" in r]
    out = []

    def higher_better(label, key, pooled=None, subset=None):
        vals = [r[key] for r in (subset if subset is not None else scored)]
        out.append((label, percentile(vals, 50), percentile(vals, 5), min(vals, default=1.0),
                    pooled))

    def lower_better(label, vals, pooled=None):
        out.append((label, percentile(vals, 50), percentile(vals, 95), max(vals, default=0.0),
                    pooled))

    higher_better("room F1", "room_f1",
                  sum(r["room_f1"] for r in scored) / max(1, len(scored)))
    widths = [e for r in scored for e in r["width_errors"]]
    lengths = [e for r in scored for e in r["length_errors"]]
    lower_better("matched-room width error (per room)", widths,
                 sum(widths) / max(1, len(widths)))
    lower_better("matched-room length error (per room)", lengths,
                 sum(lengths) / max(1, len(lengths)))
    higher_better("floor coverage", "coverage",
                  sum(r["coverage"] for r in scored) / max(1, len(scored)))
    lower_better("room overlap m²", [r["overlap_m2"] for r in scored],
                 sum(r["overlap_m2"] for r in scored) / max(1, len(scored)))
    higher_better("corner F1 at 10 cm", "corner_f1_10cm",
                  sum(r["corner_f1_10cm"] for r in scored) / max(1, len(scored)))
    for kind in ("doors", "windows"):
        with_kind = [r for r in scored if r[kind + "_gt"] or r[kind + "_predicted"]]
        for what, den in (("precision", "_predicted"), ("recall", "_gt")):
            for r in with_kind:
                r[f"{kind}_{what}"] = ratio(r[kind + "_tp"], r[kind + den])
            pooled = ratio(sum(r[kind + "_tp"] for r in with_kind),
                           sum(r[kind + den] for r in with_kind))
            higher_better(f"{kind[:-1]} {what}", f"{kind}_{what}", pooled, with_kind)
    return out, scored


def markdown(rows, scenes, command, provenance):
    def prose(text):
        return textwrap.fill(text, width=100, break_on_hyphens=False, break_long_words=False)

    def pct(v):
        return f"{100 * v:.2f} %"

    args_of = dict(scenes)
    stats, scored = summary_rows(rows)
    lines = ["## Random suite", ""]
    lines.append(prose(
        f"{len(rows)} scenes drawn from a master seed across the layout families of "
        "`floorscan simulate --list-families`, sensors, up directions (±x, ±y, ±z, tilted), "
        "units, formats (point clouds, voxel maps, fused meshes) and densities (40 k to 3 M "
        "points, a few at 10 M); each simulated, planned and scored against its ground truth "
        "(bench/accuracy/random_suite.sh, docs/eval.md). Reproduce with:"))
    lines += ["", f"    {command}", ""]
    if provenance:
        lines += [prose(provenance), ""]
    planned = [r for r in scored if r.get("classes") != ["no_plan"]]
    up_right = sum(1 for r in planned if r["up"] == "right")
    levels_gt = sum(r["levels_gt"] for r in planned)
    levels_found = sum(r["levels_matched"] for r in planned)
    lost = sum(1 for r in planned if r["levels_missed"] > 0)
    lines.append(prose(
        f"{len(rows) - len(planned)} of {len(rows)} scenes gave no plan (failed, timed out or "
        f"no room). Of the {len(planned)} with a plan: up direction right (axis and sign, no "
        f"mirror image) in {up_right}; storeys found {levels_found} of {levels_gt} (a storey "
        f"lost in {lost} scenes). Scenes without a plan score as empty plans below."))
    lines += ["", "| metric | median | 5th percentile (errors: 95th) | worst | mean or pooled |",
              "|---|---|---|---|---|"]
    for label, med, p, worst, pooled in stats:
        f = pct if "error" in label else (lambda v: f"{v:.3f}")
        pooled_text = "" if pooled is None else f(pooled)
        lines.append(f"| {label} | {f(med)} | {f(p)} | {f(worst)} | {pooled_text} |")
    lines += ["", prose("Door and window precision / recall: per scene over the scenes that have "
                        "any, pooled over all of them in the last column; errors pooled over "
                        "every matched room (IoU >= 0.5)."), ""]
    lines += failure_tables(rows, scenes)
    lines += ["", "<details><summary>Every failing scene and the arguments that reproduce it "
              "(<code>bench/accuracy/scene.sh ARGS</code>)</summary>", "",
              "| scene | failures | room F1 | coverage | `floorscan simulate` arguments |",
              "|---|---|---|---|---|"]
    for r in rows:
        classes = r.get("classes", ["no_plan"])
        if not classes:
            continue
        f1 = f"{r['room_f1']:.2f}" if "room_f1" in r else "–"
        cov = f"{r['coverage']:.2f}" if "coverage" in r else "–"
        lines.append(f"| {r['scene']} | {', '.join(classes)} | {f1} | {cov} | "
                     f"`{args_of.get(r['scene'], '')}` |")
    lines += ["", "</details>", ""]
    return "\n".join(lines)


def failure_tables(rows, scenes):
    names = dict(CLASSES)
    lines = ["| failure class | scenes | first failure of | example |", "|---|---|---|---|"]
    for key, label in CLASSES:
        having = [r for r in rows if key in r.get("classes", ["no_plan"])]
        first = [r for r in having if r.get("classes", ["no_plan"])[0] == key]
        example = having[0]["scene"] if having else ""
        lines.append(f"| {label} | {len(having)} | {len(first)} | {example} |")
    clean = sum(1 for r in rows if r.get("classes") == [])
    lines += ["", f"{clean} of {len(rows)} scenes pass every check.", ""]
    # Where the failures are: by family, sensor, format and up direction.
    args_of = dict(scenes)
    for title, pick in (("family", lambda a: a.split()[1].split("/")[-1]),
                        ("sensor", lambda a: a.split("--sensor ")[1].split()[0]
                         + (" + drift" if "--drift" in a else "")),
                        ("format", lambda a: a.split("--format ")[1].split()[0]),
                        ("up", lambda a: UP_NAMES.get(a.split("--up ")[1].split()[0], "tilted"))):
        groups = {}
        for r in rows:
            groups.setdefault(pick(args_of.get(r["scene"], "x x")), []).append(r)
        lines += [f"| {title} | scenes | failing | first failures |", "|---|---|---|---|"]
        for value in sorted(groups):
            g = groups[value]
            firsts = {}
            for r in g:
                c = r.get("classes", ["no_plan"])
                if c:
                    firsts[c[0]] = firsts.get(c[0], 0) + 1
            text = ", ".join(f"{names[k]} {n}" for k, n in sorted(firsts.items(),
                                                                     key=lambda kv: -kv[1]))
            failing = sum(1 for r in g if r.get("classes", ["no_plan"]))
            lines.append(f"| {value} | {len(g)} | {failing} | {text} |")
        lines.append("")
    return lines


def report(argv):
    results_dir, scenes_path = argv[0], argv[1]
    opts = {"--command": "bench/accuracy/random_suite.sh", "--markdown": None,
            "--summary": None, "--provenance": ""}
    rest = argv[2:]
    for i in range(0, len(rest) - 1, 2):
        opts[rest[i]] = rest[i + 1]
    scenes = read_scenes(scenes_path)
    rows = [scene_metrics(results_dir, name) for name, _ in scenes]
    text = markdown(rows, scenes, opts["--command"], opts["--provenance"])
    if opts["--markdown"]:
        with open(opts["--markdown"], "w") as f:
            f.write(text)
    if opts["--summary"]:
        with open(opts["--summary"], "w") as f:
            json.dump({"scenes": rows}, f, indent=1)
    print(text)


def compare(actual, op, value):
    if op == "==":
        return str(actual) == value if isinstance(actual, str) else float(actual) == float(value)
    a, v = float(actual), float(value)
    return {">=": a >= v, "<=": a <= v, ">": a > v, "<": a < v}[op]


def check(argv):
    checks_path, known_path = argv[0], argv[1]
    known = set()
    for line in open(known_path):
        line = line.split("#", 1)[0].split()
        if len(line) >= 2:
            known.add((line[0], line[1]))
    rows = {}
    for i in range(2, len(argv) - 1, 2):
        for name, _ in read_scenes(argv[i + 1]):
            rows[name] = scene_metrics(argv[i], name)
    failed = passed = expected = unexpected = 0
    for line in open(checks_path):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        scene, metric, op, value = (p.strip() for p in line.split("|"))
        row = rows.get(scene)
        if row is None:
            print(f"guard: FAIL {scene}: not in the scene list")
            failed += 1
            continue
        ok = row.get("status") == "ok" and metric in row and compare(row[metric], op, value)
        actual = row.get(metric, row.get("status"))
        listed = (scene, metric) in known
        if ok and listed:
            unexpected += 1
            print(f"guard: UNEXPECTED PASS {scene} {metric} = {actual} ({op} {value}): "
                  "remove its line from known_failures.txt")
        elif ok:
            passed += 1
        elif listed:
            expected += 1
            print(f"guard: known failure {scene} {metric} = {actual} (needs {op} {value})")
        else:
            failed += 1
            print(f"guard: FAIL {scene} {metric} = {actual} (needs {op} {value})")
    print(f"guard: {passed} passed, {expected} known failures, {unexpected} unexpected passes, "
          f"{failed} failed")
    return 1 if failed else 0


def update(argv):
    target, section_path = argv
    section = open(section_path).read().rstrip("\n") + "\n"
    lines = open(target).read().splitlines(keepends=True) if os.path.exists(target) else []
    start = next((i for i, l in enumerate(lines) if l.rstrip() == "## Random suite"), None)
    if start is None:
        if lines and lines[-1].strip():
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


def main():
    commands = {"generate": generate, "report": report, "check": check, "update": update}
    if len(sys.argv) < 2 or sys.argv[1] not in commands:
        print(__doc__, file=sys.stderr)
        return 2
    return commands[sys.argv[1]](sys.argv[2:]) or 0


if __name__ == "__main__":
    sys.exit(main())
