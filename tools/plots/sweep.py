#!/usr/bin/python3
"""The plot of a parameter sweep (lida sweep): chosen summary values against a swept parameter,
one panel per value, one line per combination of the other swept parameters.

Usage: sweep.py DIR --x COLUMN --y COLUMN [--y COLUMN]... [--by COLUMN]...
       (reads DIR/sweep.csv, writes DIR/sweep.png; sweep.yaml names the columns used)

Numbers on the x axis are placed by value; other values (lists, words) one after another in
the order of the points. true/false are plotted as 1/0; empty fields (a value a point's summary
did not have) are gaps.

Exit codes: 0 done, 2 bad input, 3 matplotlib cannot be imported (the runner reports it as a
warning and keeps the data).
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:  # pragma: no cover - depends on the machine
    print(f"sweep.py: cannot import matplotlib ({exc}); install python3-matplotlib", file=sys.stderr)
    sys.exit(3)


def number(text):
    """The field as a float, or None (empty or not a number)."""
    if text is None or text == "":
        return None
    if text in ("true", "false"):
        return 1.0 if text == "true" else 0.0
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def main(argv):
    parser = argparse.ArgumentParser(prog="sweep.py", description=__doc__.splitlines()[0])
    parser.add_argument("dir")
    parser.add_argument("--x", required=True)
    parser.add_argument("--y", action="append", required=True)
    parser.add_argument("--by", action="append", default=[])
    try:
        args = parser.parse_args(argv[1:])
    except SystemExit:
        return 2
    src = os.path.join(args.dir, "sweep.csv")
    if not os.path.exists(src):
        print(f"sweep.py: {src} not found", file=sys.stderr)
        return 2
    with open(src, newline="") as f:
        reader = csv.DictReader(f)
        columns = reader.fieldnames or []
        rows = list(reader)
    for c in [args.x] + args.y + args.by:
        if c not in columns:
            print(f"sweep.py: {src} has no column '{c}'", file=sys.stderr)
            return 2

    # x: by value when every value is a number, else in the order of the points.
    xs_text = [r[args.x] for r in rows]
    numeric_x = all(number(t) is not None for t in xs_text if t != "")
    categories = []
    for t in xs_text:
        if t not in categories:
            categories.append(t)

    def x_of(text):
        return number(text) if numeric_x else float(categories.index(text))

    # One line per combination of the other swept parameters, in the order first met.
    groups = {}
    for r in rows:
        key = tuple((b, r[b]) for b in args.by)
        groups.setdefault(key, []).append(r)

    n = len(args.y)
    fig, axes = plt.subplots(n, 1, figsize=(7, 3.2 * n + 0.6), squeeze=False, sharex=True, constrained_layout=True)
    for ax, y in zip(axes[:, 0], args.y):
        for key, members in groups.items():
            pts = sorted((x_of(r[args.x]), number(r[y])) for r in members if r[args.x] != "")
            xs = [p[0] for p in pts]
            ys = [float("nan") if p[1] is None else p[1] for p in pts]
            label = ", ".join(f"{b} = {v}" for b, v in key) if key else None
            ax.plot(xs, ys, marker="o", markersize=4, label=label)
        ax.set_ylabel(y)
        ax.grid(True, alpha=0.3)
        if len(groups) > 1:
            ax.legend(fontsize="small")
    bottom = axes[-1, 0]
    bottom.set_xlabel(args.x)
    if not numeric_x:
        bottom.set_xticks(range(len(categories)))
        bottom.set_xticklabels(categories, rotation=20, ha="right")
    fig.suptitle(f"sweep: {', '.join(args.y)} against {args.x}", fontsize="medium")

    target = os.path.join(args.dir, "sweep.png")
    part = target + ".part"
    try:
        fig.savefig(part, format="png", dpi=120)
        os.replace(part, target)
    except BaseException:
        if os.path.exists(part):
            os.remove(part)
        raise
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
