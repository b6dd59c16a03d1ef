#!/usr/bin/env python3
"""Prints the median of every criterion benchmark under target/criterion as a Markdown table.

Run after `cargo bench`: `python3 benches/medians.py [FILTER]`. BENCHMARKS.md's tables are
copied from its output.
"""
import glob
import json
import os
import sys


def fmt(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def main():
    pattern = sys.argv[1] if len(sys.argv) > 1 else ""
    rows = []
    for path in glob.glob("target/criterion/**/new/estimates.json", recursive=True):
        bench = os.path.dirname(os.path.dirname(path))
        with open(os.path.join(os.path.dirname(path), "benchmark.json")) as f:
            full_id = json.load(f)["full_id"]
        if pattern not in full_id:
            continue
        with open(path) as f:
            median = json.load(f)["median"]["point_estimate"]
        rows.append((full_id, median, bench))
    print("| benchmark | median |")
    print("|---|---|")
    for full_id, median, _ in sorted(rows):
        print(f"| `{full_id}` | {fmt(median)} |")


if __name__ == "__main__":
    main()
