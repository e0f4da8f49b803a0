#!/usr/bin/python3
"""Plots and report.md for one run folder (out/<scene>/), from the files the run wrote:
history.csv, run.json, profile_<tag>.csv (sheet), die_<tag>.csv (die).

    /usr/bin/python3 tools/flexdie_report.py out/al1060_elastic_die

Writes history.png (h and piston force against stroke, or pressure against h), profiles.png
(thickness and strains against the initial radius at every reported height and, for a run
stopped by a numerical diagnostic, at its last committed state, profile_stop.csv), die.png (the die
cloud, undeformed and deformed, coloured by equivalent strain) and report.md. The coupler runs it
at the end of a scene with `output { plots: true }`.
"""
import csv
import glob
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows if r.get(name, "") != ""]


def tag_height(path, prefix):
    m = re.search(prefix + r"_h([0-9.]+)\.csv$", path)
    return float(m.group(1)) if m else None


# Fixed margins for the two-panel figures: tight_layout() costs much of the report's time.
PAIR_MARGINS = dict(left=0.07, right=0.98, bottom=0.13, top=0.97, wspace=0.25)


def plot_history(folder, history):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    if column(history, "stroke"):
        axes[0].plot(column(history, "stroke"), column(history, "h"))
        axes[0].set_xlabel("stroke s [mm]")
        axes[0].set_ylabel("bulge height h [mm]")
        axes[1].plot(column(history, "stroke"), [f / 1000 for f in column(history, "piston_force")])
        axes[1].set_xlabel("stroke s [mm]")
        axes[1].set_ylabel("piston force [kN]")
    else:
        axes[0].plot(column(history, "h"), column(history, "pressure"))
        axes[0].set_xlabel("bulge height h [mm]")
        axes[0].set_ylabel("pressure [MPa]")
        axes[1].plot(column(history, "h"), column(history, "pole_thickness"))
        axes[1].set_xlabel("bulge height h [mm]")
        axes[1].set_ylabel("pole thickness [mm]")
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.subplots_adjust(**PAIR_MARGINS)
    fig.savefig(os.path.join(folder, "history.png"), dpi=110)
    plt.close(fig)


def plot_profiles(folder, profiles):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for h, rows in profiles:
        r0 = column(rows, "r0")
        axes[0].plot(r0, column(rows, "t"), label=f"h = {h:g}")
        axes[1].plot(r0, column(rows, "eps_r"), label=f"eps_r, h = {h:g}")
        axes[1].plot(r0, column(rows, "eps_theta"), "--", label=f"eps_theta, h = {h:g}")
    axes[0].set_ylabel("thickness [mm]")
    axes[1].set_ylabel("logarithmic strain")
    for a in axes:
        a.set_xlabel("initial radius r0 [mm]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.subplots_adjust(**PAIR_MARGINS)
    fig.savefig(os.path.join(folder, "profiles.png"), dpi=110)
    plt.close(fig)


def plot_die(folder, die_rows, h):
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.scatter(column(die_rows, "r0"), column(die_rows, "z0"), s=2, c="0.8", label="initial")
    sc = ax.scatter(column(die_rows, "r"), column(die_rows, "z"), s=6,
                    c=column(die_rows, "equivalent_strain"), cmap="viridis", label=f"h = {h:g}")
    fig.colorbar(sc, label="equivalent strain")
    ax.set_aspect("equal")
    ax.set_xlabel("r [mm]")
    ax.set_ylabel("z [mm]")
    ax.legend(fontsize=7)
    fig.subplots_adjust(left=0.12, right=0.97, bottom=0.1, top=0.97)
    fig.savefig(os.path.join(folder, "die.png"), dpi=110)
    plt.close(fig)


def main(folder):
    history = read(os.path.join(folder, "history.csv"))
    record = json.load(open(os.path.join(folder, "run.json")))
    profiles = sorted((tag_height(p, "profile"), read(p))
                      for p in glob.glob(os.path.join(folder, "profile_h*.csv")))
    dies = sorted((tag_height(p, "die"), p) for p in glob.glob(os.path.join(folder, "die_h*.csv")))
    # A run stopped by a numerical diagnostic leaves its last committed state under "stop".
    stop_h = float(history[-1]["h"]) if history and history[-1].get("h", "") != "" else None
    if stop_h is not None and os.path.exists(os.path.join(folder, "profile_stop.csv")):
        profiles.append((stop_h, read(os.path.join(folder, "profile_stop.csv"))))
    if stop_h is not None and os.path.exists(os.path.join(folder, "die_stop.csv")):
        dies.append((stop_h, os.path.join(folder, "die_stop.csv")))
    plot_history(folder, history)
    images = ["history.png"]
    if profiles:
        plot_profiles(folder, profiles)
        images.append("profiles.png")
    if dies:
        plot_die(folder, read(dies[-1][1]), dies[-1][0])
        images.append("die.png")

    lines = [f"# {record['scene']}", "",
             f"Scene file `{record['scene_file']}`; {record['increments']} increments; "
             f"completed: {record['completed']} ({record['end_reason']}).", ""]
    lines += ["| process | wall time [s] | phases [s] |", "|---|---|---|"]
    for p in record["processes"]:
        phases = ", ".join(f"{k} {v:.3f}" for k, v in sorted(p["phases_s"].items()))
        lines.append(f"| {p['role']} | {p['wall_time_s']:.3f} | {phases} |")
    lines += ["", "| controlling limit | increments |", "|---|---|"]
    for kind, count in sorted(record.get("controlling_limits", {}).items(), key=lambda kv: -int(kv[1])):
        lines.append(f"| {kind} | {count} |")
    if profiles:
        lines += ["", "| h [mm] | pole thickness [mm] | min thickness [mm] | eps_r pole | eps_theta pole |",
                  "|---|---|---|---|---|"]
        for h, rows in profiles:
            t = column(rows, "t")
            lines.append(f"| {h:g} | {t[0]:.4f} | {min(t):.4f} | {float(rows[0]['eps_r']):.4f} | "
                         f"{float(rows[0]['eps_theta']):.4f} |")
    last = history[-1]
    lines += ["", "Final state: " + ", ".join(f"{k} = {last[k]}" for k in
                                              ("stroke", "pressure", "h", "piston_force", "pole_thickness")
                                              if last.get(k, "") != ""), ""]
    lines += [f"![{name}]({name})" for name in images]
    with open(os.path.join(folder, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: flexdie_report.py RUN_FOLDER")
    main(sys.argv[1])
