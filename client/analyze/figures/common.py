"""Helpers shared by the chapter scripts: run build/bin/sleigh-analyze, read its JSON/CSV, save
small PNGs, and record each figure's numbers (the text's claim beside ours) for the gallery.

Every number a figure shows comes from sleigh-analyze; the scripts only choose the runs, draw
and compare. Run from the repository root (make_figures.sh does).
"""
import csv
import io
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TOOL = os.environ.get("SLEIGH_ANALYZE", os.path.join(ROOT, "build", "bin", "sleigh-analyze"))
GALLERY = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gallery")
WORK = os.environ.get("SLEIGH_FIGURES_WORK", os.path.join(ROOT, "build", "figures"))
DPI = 100


def run(*args):
    """stdout of sleigh-analyze ARGS (raises with its one-line error on failure)."""
    cmd = [TOOL] + [str(a) for a in args]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s: %s" % (" ".join(cmd), r.stderr.strip()))
    return r.stdout


def run_json(*args):
    return json.loads(run(*args))


def parse_csv(text):
    """Rows of a CSV as dicts of floats ('#' lines skipped)."""
    lines = [l for l in text.splitlines() if l and not l.startswith("#")]
    rows = []
    for r in csv.DictReader(io.StringIO("\n".join(lines))):
        rows.append({k: float(v) for k, v in r.items()})
    return rows


def run_csv(*args):
    return parse_csv(run(*args))


def sweep(name, *args):
    """A resumable sweep into build/figures/NAME.csv (rerunning the script resumes it)."""
    os.makedirs(WORK, exist_ok=True)
    out = os.path.join(WORK, name + ".csv")
    summary = json.loads(run("sweep", *args, "--out", out, "--progress", "10"))
    sys.stderr.write("  sweep %s: %d points (%d computed, %d resumed, %d failed) in %.1f s\n" % (
        name, summary["points"], summary["computed"], summary["resumed"], summary["failed_points"],
        summary["seconds"]))
    with open(out) as f:
        return parse_csv(f.read())


def save(fig, name):
    os.makedirs(GALLERY, exist_ok=True)
    path = os.path.join(GALLERY, name)
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    sys.stderr.write("  wrote %s\n" % os.path.relpath(path, ROOT))
    return name


def fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return ("%." + str(digits) + "g") % v


def write_numbers(chapter, numbers):
    """build/figures/CHAPTER.json: the figures' numbers, for the gallery pages and the lead."""
    os.makedirs(WORK, exist_ok=True)
    with open(os.path.join(WORK, chapter + ".json"), "w") as f:
        json.dump(numbers, f, indent=2, sort_keys=True)
    for k, v in sorted(numbers.items()):
        sys.stderr.write("  %s: %s\n" % (k, v))
