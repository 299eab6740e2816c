#!/usr/bin/env python3
"""Runs the driving scenarios of scenarios/scenarios.json through the packed FMU with fmpy.

Writes per scenario DIR/<name>.csv (time and every output of the FMU) and DIR/<name>.png
(speeds with the zones shaded, pedal and switch inputs, driving condition; energies for
drive_cycle), prints progress and finally a summary table.

    python scripts/run_scenarios.py [--fmu PATH] [--out DIR] [--step H] [--only NAME ...]

--step sets the communication step (fmpy's output_interval for Co-Simulation); by default
each scenario's output_interval from scenarios.json.
"""
import argparse
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sim  # noqa: E402

ZONE_COLOURS = ["#dbe9f6", "#fde2c8", "#dcefd9", "#f3d9ec", "#fff3bf", "#e4e4e4"]
SWITCHES = ["ignition", "reverse", "engine_failed", "autonomous"]


def shade_zones(ax, zones, label=False):
    for k, (t0, t1, text) in enumerate(zones):
        ax.axvspan(t0, t1, color=ZONE_COLOURS[k % len(ZONE_COLOURS)], alpha=0.6, lw=0, zorder=0)
        if label:
            ax.text((t0 + t1) / 2, 1.01, text, transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=7.5, clip_on=False)


def plot(name, sc, res, inp, path):
    zones = sc.get("zones", [])
    energies = name == "drive_cycle"
    n = 4 if energies else 3
    ratios = [3, 1.6, 1.4] + ([1.8] if energies else [])
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(11, 8.5 if not energies else 10.5),
                             gridspec_kw={"height_ratios": ratios})
    t = res["time"]

    ax = axes[0]
    shade_zones(ax, zones, label=True)
    ax.plot(t, res["engine_speed"], color="tab:red", lw=1.6, label=r"$\omega_2$ engine (sun)")
    ax.plot(t, res["motor_speed"], color="tab:blue", lw=1.6, label=r"$\omega_5$ DC motor (ring)")
    ax.plot(t, res["wheel_speed"], color="black", lw=2.0, label=r"$\omega_{arm}$ wheels (carrier)")
    ax.plot(t, res["speed_target"], color="tab:gray", lw=1.0, ls="--", label="speed target")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_ylabel("speed (rad/s)")
    ax.legend(loc="best", fontsize=8, framealpha=0.9)
    ax.grid(alpha=0.3)
    fig.suptitle(f"{sc['title']}  ({sc['figure']})", fontsize=12, y=0.995)

    ax = axes[1]
    shade_zones(ax, zones)
    ti = inp["time"]
    ax.plot(ti, inp["accelerator"], color="tab:green", lw=1.6, label="accelerator")
    ax.plot(ti, inp["brake"], color="tab:purple", lw=1.6, label="brake")
    styles = {"ignition": ("tab:orange", "-"), "reverse": ("tab:brown", "-"),
              "engine_failed": ("tab:red", ":"), "autonomous": ("tab:cyan", "-.")}
    for k, s in enumerate(SWITCHES):
        v = inp[s]
        if s == "ignition" and np.all(v == 1) and name != "idle":
            continue
        if s != "ignition" and not np.any(v):
            continue
        c, ls = styles[s]
        ax.plot(ti, 1.0 * v + 0.02 * (k + 1), color=c, ls=ls, lw=1.3, drawstyle="default",
                label=f"{s} (switch)")
    ax.set_ylim(-0.08, 1.15)
    ax.set_ylabel("pedals,\nswitches")
    ax.grid(alpha=0.3)
    extra = [s for s in ("speed_command", "load_torque") if np.any(inp[s])]
    handles, labels = ax.get_legend_handles_labels()
    if extra:
        ax2 = ax.twinx()
        for s, c in zip(extra, ["tab:olive", "tab:pink"]):
            unit = "rad/s" if s == "speed_command" else "N.m"
            h, = ax2.plot(ti, inp[s], color=c, lw=1.6, ls="--", label=f"{s} ({unit}, right)")
            handles.append(h)
            labels.append(h.get_label())
        ax2.set_ylabel(" / ".join(extra))
    ax.legend(handles, labels, loc="upper left", fontsize=7.5, ncol=3, framealpha=0.9)

    ax = axes[2]
    shade_zones(ax, zones)
    ax.step(t, res["driving_condition"], where="post", color="black", lw=1.4)
    ax.set_yticks(sorted(sim.CONDITIONS))
    ax.set_yticklabels([sim.CONDITIONS[k] for k in sorted(sim.CONDITIONS)], fontsize=8)
    ax.set_ylim(0.5, 7.5)
    ax.set_ylabel("driving\ncondition")
    ax.grid(alpha=0.3)

    if energies:
        ax = axes[3]
        shade_zones(ax, zones)
        for s, c in [("engine_energy", "tab:red"), ("battery_energy", "tab:blue"),
                     ("loss_energy", "tab:gray"), ("load_energy", "tab:pink"),
                     ("kinetic_energy", "tab:green")]:
            ax.plot(t, res[s], color=c, lw=1.5, label=s)
        ax.set_ylabel("energy (J)")
        ax.legend(loc="upper left", fontsize=8, ncol=3)
        ax.grid(alpha=0.3)

    axes[-1].set_xlabel("time (s)")
    axes[-1].set_xlim(t[0], t[-1])
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_csv(path, res):
    names = res.dtype.names
    cols = np.column_stack([res[n].astype(np.float64) for n in names])
    np.savetxt(path, cols, delimiter=",", header=",".join(names), comments="", fmt="%.17g")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(sim.DEFAULT_FMU), help="packed FMU (default %(default)s)")
    ap.add_argument("--out", default=str(ROOT / "results"), help="output folder (default results/)")
    ap.add_argument("--step", type=float, default=None,
                    help="communication step in s (default: each scenario's output_interval)")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="run only these scenarios")
    args = ap.parse_args(argv)

    scenarios = sim.load_scenarios()
    names = args.only or list(scenarios)
    unknown = [n for n in names if n not in scenarios]
    if unknown:
        ap.error(f"unknown scenario(s) {unknown}; known: {list(scenarios)}")
    if not pathlib.Path(args.fmu).exists():
        ap.error(f"no FMU at {args.fmu} (pack it with: bash scripts/pack.sh)")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    rows = []
    for k, name in enumerate(names, 1):
        sc = scenarios[name]
        step = args.step or sc["output_interval"]
        print(f"[{k}/{len(names)}] {name}: {sc['title']} ({sc['figure']}), "
              f"{sc['stop_time']:g} s at h = {step:g} s ...", end="", flush=True)
        t0 = time.perf_counter()
        res = sim.run_scenario(args.fmu, name, output_interval=step)
        inp = sim.read_input(name)
        write_csv(out / f"{name}.csv", res)
        plot(name, sc, res, inp, out / f"{name}.png")
        print(f" done in {time.perf_counter() - t0:.1f} s -> {out / name}.csv, .png", flush=True)
        w = res["wheel_speed"]
        i = int(np.argmax(np.abs(w)))
        rows.append((name, float(w[i]), sim.CONDITIONS.get(int(res["driving_condition"][-1]), "?"),
                     float(res["battery_energy"][-1]), float(res["engine_energy"][-1])))

    print()
    head = f"{'scenario':<16} {'top wheel speed (rad/s)':>24} {'final condition':>16} " \
           f"{'battery energy (J)':>19} {'engine energy (J)':>18}"
    print(head)
    print("-" * len(head))
    for name, top, cond, eb, ee in rows:
        print(f"{name:<16} {top:>24.4f} {cond:>16} {eb:>19.3f} {ee:>18.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
