#!/usr/bin/python3
"""Compares two sets of beltlab outputs, e.g. a calibration run serially and under mpirun.

    /usr/bin/python3 scripts/compare_results.py A B

A and B are files (.h5, .json) or folders (compared file by file: the same names, and each
pair compared as below). HDF5: the same groups, datasets and attributes, every value equal
(exactly: the runs are deterministic; NaN equals NaN); a string dataset whose name ends in
_json (study.h5's /table_json) is compared as the JSON it holds. JSON: the same keys and values.
Not compared, because they measure the machine and not the result: anything named as in
IGNORED below (timings of runs and commands: wall_time_s, dem_wall_time_s, particle_steps_per_s,
point_run_time_sum_s; timings scenes record among their results: factorise_time_s,
analyse_time_s, time_share_fem/_dem/_transfer, insertion_time_s, measure_wall_time_s,
measure_cpu_time_s, settled_particle_steps_per_s/_per_cpu_s) and created_utc (the clock); in a
study table (study.json, /table_json) the rank that ran each point
(points[i].rank); in folders, the temporary files (.NAME.tmp-PID) a killed run may leave.
Prints what it compared; exit status 0 when equal, 1 when not (each difference listed).
"""
import json
import math
import os
import re
import sys

import h5py
import numpy as np

IGNORED = {
    # Timings of a whole run or command.
    "wall_time_s", "dem_wall_time_s", "particle_steps_per_s", "point_run_time_sum_s",
    # Timings a scene records among its results (steady_clock or CPU clock, not simulated time):
    # FEM (sparse solver phases), coupled scenes (wall-time shares), packing (insertion, the
    # measured phase's throughput).
    "factorise_time_s", "analyse_time_s", "time_share_fem", "time_share_dem",
    "time_share_transfer", "insertion_time_s", "measure_wall_time_s", "measure_cpu_time_s",
    "settled_particle_steps_per_s", "settled_particle_steps_per_cpu_s",
    # The clock.
    "created_utc",
}
# Paths (as this script prints them) skipped wherever they occur: a study point's rank says which
# MPI rank ran it, not what it gave. Only under points[i], so that a result named rank (the
# calibration's covariance rank) is still compared.
IGNORED_PATHS = re.compile(r"(^|[.:/])points\[[0-9]+\]\.rank$")
TEMPORARY = re.compile(r"^\..*\.tmp-[0-9]+$")


def equal_values(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return False
    if a.dtype.kind == "f":
        return bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))
    return bool(np.all(a == b))


def compare_h5(fa, fb, where, diffs):
    counts = {"datasets": 0, "attributes": 0}

    def attrs(oa, ob, path):
        keys = (set(oa.attrs) | set(ob.attrs)) - IGNORED
        for k in sorted(keys):
            if k not in oa.attrs or k not in ob.attrs:
                diffs.append(f"{where}:{path} attribute {k} only in one file")
            elif not equal_values(oa.attrs[k], ob.attrs[k]):
                diffs.append(f"{where}:{path} attribute {k}: {oa.attrs[k]!r} != {ob.attrs[k]!r}")
            counts["attributes"] += 1

    def walk(ga, gb, path):
        attrs(ga, gb, path or "/")
        for k in sorted((set(ga) | set(gb)) - IGNORED):
            p = f"{path}/{k}"
            if k not in ga or k not in gb:
                diffs.append(f"{where}:{p} only in one file")
                continue
            a, b = ga[k], gb[k]
            if isinstance(a, h5py.Group) != isinstance(b, h5py.Group):
                diffs.append(f"{where}:{p} is a group in one file only")
            elif isinstance(a, h5py.Group):
                walk(a, b, p)
            elif k.endswith("_json") and a.dtype.kind in "SO" and b.dtype.kind in "SO":
                compare_json(json.loads(a[()]), json.loads(b[()]), f"{where}:{p}", diffs)
                counts["datasets"] += 1
                attrs(a, b, p)
            else:
                if not equal_values(a[()], b[()]):
                    diffs.append(f"{where}:{p} differs")
                counts["datasets"] += 1
                attrs(a, b, p)

    with h5py.File(fa, "r") as a, h5py.File(fb, "r") as b:
        walk(a, b, "")
    return counts


def compare_json(a, b, path, diffs):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted((set(a) | set(b)) - IGNORED):
            if IGNORED_PATHS.search(f"{path}.{k}"):
                continue
            if k not in a or k not in b:
                diffs.append(f"{path}.{k} only in one file")
            else:
                compare_json(a[k], b[k], f"{path}.{k}", diffs)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            diffs.append(f"{path}: {len(a)} != {len(b)} elements")
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(x, y, f"{path}[{i}]", diffs)
    elif isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        pass
    elif a != b or type(a) is not type(b):
        diffs.append(f"{path}: {a!r} != {b!r}")


def compare(a, b, diffs, report):
    if os.path.isdir(a) and os.path.isdir(b):
        # .NAME.tmp-PID: a file a killed run was writing (files are written then renamed).
        na, nb = ([n for n in sorted(os.listdir(d)) if not TEMPORARY.match(n)] for d in (a, b))
        for n in sorted(set(na) ^ set(nb)):
            diffs.append(f"{n}: in {a if n in na else b} only")
        for n in sorted(set(na) & set(nb)):
            compare(os.path.join(a, n), os.path.join(b, n), diffs, report)
    elif a.endswith(".h5"):
        c = compare_h5(a, b, os.path.basename(a), diffs)
        report.append(f"{a}: {c['datasets']} datasets, {c['attributes']} attributes")
    elif a.endswith(".json"):
        with open(a) as fa, open(b) as fb:
            compare_json(json.load(fa), json.load(fb), os.path.basename(a), diffs)
        report.append(f"{a}: every key")
    else:
        diffs.append(f"{a}: neither .h5, .json nor a folder")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    diffs, report = [], []
    compare(sys.argv[1], sys.argv[2], diffs, report)
    for r in report:
        print("compared", r)
    print("not compared:", ", ".join(sorted(IGNORED)), "and points[i].rank of a study table")
    for d in diffs:
        print("DIFFERENT", d)
    print(f"{len(report)} files compared, {len(diffs)} differences")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
