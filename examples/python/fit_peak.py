#!/usr/bin/python3
"""Fit the believed sensor noise R so that Fig. 2's peak falls at the paper's 23 ticks.

Fig. 2 of Dong, Franklin & Agrawal (2015) is experiment 1: lifts of 6 … 65 ticks of an object
heavier (0.3 kg) than the agent believes (0.2 kg), η fixed at 1. The agent's internal model
underestimates the load, so its estimate of the tip height runs above the truth; the error
grows while the Kalman gain is small, peaks and falls as the gain catches up with it. The
gain's growth is set by the balance of the believed proprioceptive noise R
(`modules.sms.params.sensor_noise`, its standard deviation) and the believed motor noise Q:
a larger R means the agent trusts its senses less, the gain grows more slowly and the error
peaks later and higher (docs/results.md, "Sensitivity": R = 2 mm peaks at 18 ticks, 3 mm at
21, 5 mm at 25). θ does not move Fig. 2 at all: experiment 1 fixes η at 1.

The peak is found to a fraction of a tick: the vertex of a parabola fitted to the mean error
within ±8 ticks of the highest point of its 7-tick running mean (the protocol's own
fig2 peak is the highest duration, an integer). scipy.optimize.brentq finds the R at which
it is 23 ticks; every evaluation is one reduced run of experiment 1 (`--blocks` blocks of
60 lifts, the same seed, so the function of R is deterministic).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/fit_peak.py [--blocks 8] [--threads 2]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

import lida

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "config" / "experiments" / "paper.yaml"
TARGET_TICKS = 23.0


def peak_ticks(fig2):
    """The lift duration (ticks) at which the mean error of Fig. 2 peaks, to a fraction of a tick."""
    d = fig2["duration_ticks"].to_numpy(dtype=float)
    e = fig2["mean_error_m"].to_numpy(dtype=float)
    smooth = np.convolve(e, np.ones(7) / 7, mode="same")
    smooth[:3] = smooth[-3:] = -np.inf  # the running mean is only whole inside
    top = d[int(np.argmax(smooth))]
    window = np.abs(d - top) <= 8
    a, b, _ = np.polyfit(d[window], e[window], 2)
    return -b / (2 * a) if a < 0 else top


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=8, help="blocks of 60 lifts per evaluation (the paper: 40)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--seed", type=int, default=2015)
    parser.add_argument("--bracket", type=float, nargs=2, default=(0.002, 0.005), metavar=("LOW", "HIGH"),
                        help="the interval of R searched, m (sd)")
    parser.add_argument("--xtol", type=float, default=2e-5, help="tolerance on R, m")
    args = parser.parse_args()

    evaluations = []

    def peak_minus_target(r):
        result = lida.run_experiment(PAPER, seed=args.seed, threads=args.threads, plots=False, set={
            "protocol.params.experiments": "[exp1]",
            "protocol.params.blocks": args.blocks,
            "agent.modules.sms.params.sensor_noise": r,
        })
        peak = peak_ticks(result.fig2)
        evaluations.append((r, peak, result.summary["fig2"]["peak_duration_ticks"]))
        print(f"  R = {r * 1e3:.4f} mm: peak at {peak:.2f} ticks (highest duration {evaluations[-1][2]})", flush=True)
        return peak - TARGET_TICKS

    start = time.perf_counter()
    low, high = args.bracket
    try:
        fitted = brentq(peak_minus_target, low, high, xtol=args.xtol)
    except ValueError:
        print(f"fit_peak: the peak is not at {TARGET_TICKS:g} ticks anywhere in R = [{low}, {high}] m "
              f"(at the ends: {evaluations[0][1]:.2f} and {evaluations[-1][1]:.2f} ticks)", file=sys.stderr)
        return 1
    seconds = time.perf_counter() - start
    _, peak, _ = min(evaluations, key=lambda e: abs(e[0] - fitted))
    print(f"fitted R = {fitted * 1e3:.3f} mm (sensor_noise = {fitted:.6f} m; the agent file has 3 mm), "
          f"peak {peak:.2f} ticks")
    print(f"evaluations: {len(evaluations)} reduced runs of experiment 1 ({args.blocks} blocks × 60 lifts)")
    print(f"wall time: {seconds:.1f} s ({seconds / len(evaluations):.2f} s per evaluation)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
