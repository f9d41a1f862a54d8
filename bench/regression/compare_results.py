#!/usr/bin/env python3
"""Compares two beltlab JSON summaries result by result, to the bit.

    compare_results.py OLD.json NEW.json

Prints every result that differs (exactly: float equality), every result only one of them has,
and a last line "identical: N results" or "differ: K of N results". Timing results (wall and CPU
times, time shares, rates) are not compared: they measure the machine, not the physics.
Exit status 0 when no common result differs, 1 otherwise.
"""
import json
import sys

TIMING = ("wall_time_s", "cpu_time_s", "time_share_", "particle_steps_per_s", "factorise_time_s",
          "insertion_time_s", "_per_cpu_s", "analyse_time_s",
          "solve_time_s", "assemble_time_s", "_time_s_per", "seconds")


def is_timing(key):
    return any(t in key for t in TIMING)


def flatten(node, prefix=""):
    out = {}
    if isinstance(node, dict):
        for k, v in node.items():
            out.update(flatten(v, f"{prefix}{k}."))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.update(flatten(v, f"{prefix}{i}."))
    else:
        out[prefix[:-1]] = node
    return out


def results(path):
    with open(path) as f:
        j = json.load(f)
    skip = {"inputs", "input_units", "units", "warnings", "code_version", "git_version",
            "created_utc", "command_line", "wall_time_s", "particle_steps_per_s"}
    return {k: v for k, v in flatten({k: v for k, v in j.items() if k not in skip}).items()
            if not is_timing(k)}


def main():
    old, new = results(sys.argv[1]), results(sys.argv[2])
    common = sorted(set(old) & set(new))
    differ = [k for k in common if old[k] != new[k]]
    for k in differ:
        print(f"  differs: {k}: {old[k]!r} -> {new[k]!r}")
    for k in sorted(set(new) - set(old)):
        print(f"  new only: {k}")
    for k in sorted(set(old) - set(new)):
        print(f"  old only: {k}")
    if differ:
        print(f"differ: {len(differ)} of {len(common)} results")
        return 1
    print(f"identical: {len(common)} results")
    return 0


if __name__ == "__main__":
    sys.exit(main())
