#!/usr/bin/env python3
"""Compares two folders made by tools/behaviour-snapshot, file by file, byte for byte, except
the wall-clock fields (they differ between identical runs):
  - summary.json: wall_time_s, real_time_factor, profile, and command (issue #15: the argument
    list that remakes a run; BEFORE has none, and it holds paths);
  - CSV columns wall_time_s, real_time_factor, update_mean_us_wall, rss_start_mb, rss_end_mb;
  - localization_summary.txt / eval stdout: the wall time per update, resident memory lines;
  - eval mission's stdout table: its last column (rtf);
  - config.yaml may gain keys (a new named config value): every line of BEFORE must appear in
    AFTER, in order, and the added lines are listed.
Files only in AFTER that an eval made as a predefined sweep (issue #15: its manifest, logs/,
status/, report/, and runs/ where it had none) are counted as added, not as differences.
With --subset, only AFTER's files are compared (a partial snapshot).
Exit 0 when everything else is identical, 1 otherwise (each difference on a line)."""
import csv
import io
import json
import os
import re
import sys

TIMING_KEYS = {"wall_time_s", "real_time_factor", "profile", "command"}
TIMING_COLUMNS = {"wall_time_s", "real_time_factor", "update_mean_us_wall", "rss_start_mb",
                  "rss_end_mb"}
TEXT_PATTERNS = [
    (re.compile(r"wall time per update mean \S+ us"), "wall time per update mean <t> us"),
    (re.compile(r"resident memory.*"), "resident memory <mb>"),
    (re.compile(r"\s+\d+\s*$", re.M), " <rtf>"),
]


SWEEP_FILES = re.compile(r"^eval_[a-z]+/(manifest\.(json|csv)|(logs|status|report|runs)/.*)$")


def files_under(root):
    found = set()
    for folder, _, names in os.walk(root):
        for name in names:
            found.add(os.path.relpath(os.path.join(folder, name), root))
    return found


def strip_json(value):
    if isinstance(value, dict):
        return {k: strip_json(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [strip_json(v) for v in value]
    return value


def normalise(path, data):
    name = os.path.basename(path)
    if name.endswith(".json"):
        return json.dumps(strip_json(json.loads(data)), sort_keys=True).encode()
    if name.endswith(".csv"):
        rows = list(csv.reader(io.StringIO(data.decode())))
        if rows:
            keep = [i for i, h in enumerate(rows[0]) if h not in TIMING_COLUMNS]
            rows = [[row[i] for i in keep if i < len(row)] for row in rows]
        return repr(rows).encode()
    if name.endswith(".txt") or name == "eval_localization.stdout":
        text = data.decode()
        for pattern, replacement in TEXT_PATTERNS[:2]:
            text = pattern.sub(replacement, text)
        return text.encode()
    if name == "eval_mission.stdout":
        return TEXT_PATTERNS[2][0].sub(TEXT_PATTERNS[2][1], data.decode()).encode()
    return data


def added_config_lines(x, y):
    """The lines y adds to x when y keeps every line of x in order, else None."""
    old, new = x.decode().splitlines(), y.decode().splitlines()
    added, i = [], 0
    for line in new:
        if i < len(old) and line == old[i]:
            i += 1
        else:
            added.append(line)
    return added if i == len(old) else None


def main():
    before, after = sys.argv[1], sys.argv[2]
    skip = re.compile(r"(\.stderr$)")  # progress lines and wall-clock figures
    a, b = files_under(before), files_under(after)
    subset = "--subset" in sys.argv[3:]
    problems = [] if subset else [
        f"only in {before}: {f}" for f in sorted(a - b) if not skip.search(f)]
    added = sorted(f for f in b - a if SWEEP_FILES.match(f))
    problems += [f"only in {after}: {f}" for f in sorted(b - a)
                 if not skip.search(f) and not SWEEP_FILES.match(f)]
    same = 0
    added_keys = set()
    for f in sorted(a & b):
        if skip.search(f):
            continue
        x = open(os.path.join(before, f), "rb").read()
        y = open(os.path.join(after, f), "rb").read()
        if x == y or normalise(f, x) == normalise(f, y):
            same += 1
        elif os.path.basename(f) == "config.yaml" and added_config_lines(x, y) is not None:
            same += 1
            added_keys.update(added_config_lines(x, y))
        else:
            problems.append(f"differs: {f}")
    for p in problems:
        print(p)
    for line in sorted(added_keys):
        print(f"config.yaml adds: {line.strip()}")
    if added:
        print(f"{len(added)} files added by evals that are sweeps (manifest, logs, status, report, "
              "runs)")
    print(f"{same} files identical (timing fields aside), {len(problems)} differences")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
