#!/usr/bin/env python3
"""Runs the tournament on the 1999 study's environments and writes the tables of RESULTS.md.

Usage: python3 scripts/environments.py [DATA_DIR] [OUT_DIR]
  DATA_DIR  default ../shared/data/environments (environments.toml and one CSV each)
  OUT_DIR   default target/environments (one JSON report per environment and mode)

Cells written as NumPy reprs (`np.float64(1.5)`) are cleaned into OUT_DIR first (the
tournament itself rejects them with a diagnostic). Every run uses --binarize median (the
study's coding) and --shuffle (some files are sorted by the criterion). Fitting runs the whole
field; cross-validation runs 100 repeats, of the named heuristics and of the field. Reports
already in OUT_DIR are reused, so an interrupted run picks up where it stopped; a field report
made with fewer repeats is marked in the table with its count.
"""
import json
import os
import re
import subprocess
import sys
import tomllib

DATA = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/environments"
OUT = sys.argv[2] if len(sys.argv) > 2 else "target/environments"
BIN = os.environ.get("SATISFICE", "target/release/satisfice")
NAMED = ["take_the_best", "minimalist", "dawes", "franklin", "regression"]


def run(env, csv, extra, out):
    if os.path.exists(out):
        return json.load(open(out))
    header = open(csv).readline().strip().split(",")
    keep = set(env["cues"]) | {env["criterion"], env.get("object")}
    args = [BIN, "tournament", "--csv", csv, "--criterion", env["criterion"],
            "--binarize", "median", "--shuffle", "--format", "json", "--top", "5"]
    if env.get("object"):
        args += ["--object", env["object"]]
    for col in header:
        if col not in keep:
            args += ["--exclude", col]
    args += extra
    print(" ".join(args), file=sys.stderr, flush=True)
    text = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    with open(out + ".tmp", "w") as f:
        f.write(text)
    os.replace(out + ".tmp", out)
    return json.loads(text)


def main():
    os.makedirs(OUT, exist_ok=True)
    envs = tomllib.load(open(os.path.join(DATA, "environments.toml"), "rb"))["environment"]
    rows = []
    for env in envs:
        src = os.path.join(DATA, env["file"])
        csv = os.path.join(OUT, env["file"])
        text = re.sub(r"np\.float64\(([^)]*)\)", r"\1", open(src).read())
        with open(csv, "w") as f:
            f.write(text)
        name = env["name"]
        fit = run(env, csv, [], os.path.join(OUT, f"{name}.fit.json"))
        cv_named = run(env, csv, ["--cv", "--repeats", "100", "--named-only"],
                       os.path.join(OUT, f"{name}.cv-named.json"))
        cv = run(env, csv, ["--cv", "--repeats", "100"], os.path.join(OUT, f"{name}.cv.json"))
        rows.append((env, fit, cv_named, cv))
    print_tables(rows)


def named(report):
    return {n["name"]: n for n in report["named"]}


def print_tables(rows):
    print("| environment | objects | cues | " + " | ".join(NAMED) + " | field best | TTB rank | seconds |")
    print("|---|---:|---:|" + "---:|" * (len(NAMED) + 3))
    sums = {k: [0.0, 0.0] for k in NAMED + ["best"]}
    for env, fit, cv_named, cv in rows:
        f, c = named(fit), named(cv_named)
        # A field report made with fewer repeats (reused from OUT_DIR) is marked.
        field_repeats = cv["repeats"]
        cells = []
        for k in NAMED:
            cells.append(f"{f[k]['accuracy']:.1f} / {c[k]['accuracy']:.1f} ± {c[k]['accuracy_sd']:.1f}")
            sums[k][0] += f[k]["accuracy"]
            sums[k][1] += c[k]["accuracy"]
        best_fit = fit["leaderboard"][0]["accuracy"]
        best_cv = cv["leaderboard"][0]["accuracy"]
        sums["best"][0] += best_fit
        sums["best"][1] += best_cv
        rank = named(cv)["take_the_best"]["rank"]
        star = "" if field_repeats >= 100 else f" ({field_repeats} rep.)"
        seconds = fit["seconds"] + cv_named["seconds"] + cv["seconds"]
        print(f"| {env['name']} | {fit['environment']['objects']} | {len(fit['environment']['cues'])} | "
              + " | ".join(cells)
              + f" | {best_fit:.1f} / {best_cv:.1f}{star} | {named(fit)['take_the_best']['rank']} / {rank} | {seconds:.0f} |")
    n = len(rows)
    print("| **mean** | | | " + " | ".join(f"**{sums[k][0]/n:.1f} / {sums[k][1]/n:.1f}**" for k in NAMED)
          + f" | **{sums['best'][0]/n:.1f} / {sums['best'][1]/n:.1f}** | | |")
    print()
    print("| environment | " + " | ".join(NAMED) + " |")
    print("|---|" + "---:|" * len(NAMED))
    fr = {k: 0.0 for k in NAMED}
    for env, fit, cv_named, cv in rows:
        c = named(cv_named)
        for k in NAMED:
            fr[k] += c[k]["frugality"]
        print(f"| {env['name']} | " + " | ".join(f"{c[k]['frugality']:.2f}" for k in NAMED) + " |")
    print("| **mean** | " + " | ".join(f"**{fr[k]/len(rows):.2f}**" for k in NAMED) + " |")


if __name__ == "__main__":
    main()
