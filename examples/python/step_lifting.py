#!/usr/bin/python3
"""Step the paper's lifting agent cycle by cycle through one lift and plot its estimate of the
tip height against the truth.

The agent (config/agents/lifting.yaml) starts from the saved post-grasp state of the youBot
world (`start.grasped`) holding a 0.3 kg object it believes to weigh 0.2 kg, so its internal
model underestimates the load and its estimate runs above the true tip height, as in Fig. 2.
Each cognitive cycle is stepped tick by tick: after every tick the sensory-motor system's
estimate (its `estimate` event, the data of --trace) and the world's ground truth are read.
The plot marks where each cognitive cycle began.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/step_lifting.py [--ticks 120] [--out step_lifting.png]
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import lida  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
LIFTING = ROOT / "config" / "agents" / "lifting.yaml"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=120, help="ticks of the lift to run")
    parser.add_argument("--mass", type=float, default=0.3, help="the object's true mass, kg (the agent believes 0.2)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="step_lifting.png", help="the plot (PNG)")
    args = parser.parse_args()

    # η fixed at 1, as in experiment 1: the plain Kalman filter, no memory of errors.
    agent = lida.Agent(LIFTING, record=["estimate"],
                       set={"modules.sms.params.eta_policy": "fixed", "modules.sms.params.eta": 1.0})
    agent.reset_trial({"start.grasped": 1, "object.mass": args.mass}, seed=args.seed)
    ticks, estimate, truth, cycle_starts = [], [], [], []
    while agent.tick_count < args.ticks:
        cycle = agent.cycle
        cycle_starts.append(agent.tick_count)
        # one cognitive cycle, one tick at a time
        while agent.cycle == cycle and agent.tick_count < args.ticks:
            agent.tick()
            (event,) = agent.events(kinds="estimate", clear=True)
            ticks.append(agent.tick_count)
            estimate.append(event["data"]["tip_z"] * 1e3)
            truth.append(agent.world.ground_truth()["tip.z"] * 1e3)
        print(f"cycle {cycle:3d}: ticks {cycle_starts[-1]:3d}-{agent.tick_count:3d}, "
              f"estimate {estimate[-1]:7.2f} mm, truth {truth[-1]:7.2f} mm, error {estimate[-1] - truth[-1]:+.3f} mm")

    errors = [e - t for e, t in zip(estimate, truth)]
    peak = max(range(len(errors)), key=errors.__getitem__)
    print(f"{len(cycle_starts)} cognitive cycles, {agent.tick_count} ticks; largest error "
          f"{errors[peak]:+.3f} mm at tick {ticks[peak]}")

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5), height_ratios=[2, 1])
    top.plot(ticks, truth, label="true tip height", color="black")
    top.plot(ticks, estimate, label="the agent's estimate", color="tab:red", linestyle="--")
    top.set_ylabel("tip height (mm)")
    top.legend(loc="lower right")
    top.set_title(f"Lifting {args.mass:g} kg believed 0.2 kg, stepped cycle by cycle")
    bottom.plot(ticks, errors, color="tab:red")
    bottom.axhline(0, color="grey", linewidth=0.8)
    bottom.set_ylabel("estimate − truth (mm)")
    bottom.set_xlabel("tick of the lift")
    for axis in (top, bottom):
        for start in cycle_starts[1:]:
            axis.axvline(start, color="tab:blue", alpha=0.25, linewidth=0.8)
    bottom.text(0.99, 0.95, "blue lines: a cognitive cycle begins", transform=bottom.transAxes, ha="right", va="top",
                fontsize=8, color="tab:blue")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
