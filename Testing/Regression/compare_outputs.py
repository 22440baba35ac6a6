#!/usr/bin/env python3
"""Before/after oracle for refactors: runs the documented commands with one `fatigueik` and
compares what two builds wrote, JSON value by value and VTK data array by array.

  compare_outputs.py run EXE DIR        run the commands with EXE, outputs into DIR
  compare_outputs.py compare BEFORE AFTER [--tolerance T]
                                        compare two such folders; exit 1 on any difference
                                        that is not listed as intended

Numbers compare exactly by default (--tolerance is relative, for last-bit changes). The
intended differences of a change are listed in INTENDED below, each with its reason; the
report names every one it applied, so a reader sees what changed on purpose. Timing fields
(seconds, threads) and file names never compare. VTK's Python (/usr/bin/python3) reads the
.vtp/.vtu/.pvd files.
"""
import argparse
import json
import math
import os
import subprocess
import sys

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Data")

# name -> arguments; {out} is the output folder, {data} the Data folder.
COMMANDS = {
    "model": ["model", "--json"],
    "model_female": ["model", "--json", "--sex", "female"],
    "posture": ["posture", "-o", "{out}/posture.vtp", "--dof", "r_shoulder_flexion=45"],
    "solve": ["solve", "--target", "0.45,1.30,0.20", "--json", "-o", "{out}/solve.vtp"],
    "solve_crouch": ["solve", "--target", "0.4,0.3,0.25", "--strategy", "crouch", "--json"],
    "solve_arm": ["solve", "--target", "0.3,1.2,0.35", "--chain", "arm", "--json"],
    "solve_seated_left": ["solve", "--target", "0.4,0.9,-0.2", "--strategy", "seated",
                          "--hand", "left", "--json"],
    "endurance": ["endurance", "--group", "shoulder", "--load", "0.3", "--json"],
    "hold": ["hold", "--target", "0.45,1.2,0.25", "--load", "3", "--duration", "300", "--json",
             "--csv", "{out}/hold.csv", "-o", "{out}/hold.vtp"],
    "hold_arm": ["hold", "--target", "0.3,1.2,0.35", "--chain", "arm", "--load", "1",
                 "--duration", "60", "--json"],
    "reach": ["reach", "--depth", "4", "--load", "2", "--hold", "60", "--json",
              "-o", "{out}/reach.vtu"],
    "reach_arm": ["reach", "--chain", "arm", "--depth", "4", "--load", "1", "--hold", "30",
                  "--unreachable", "--json", "-o", "{out}/reach_arm.vtu"],
    "reach_adaptive": ["reach", "--chain", "arm", "--depth", "3", "--load", "2", "--hold", "30",
                       "--adaptive-hold", "--json", "-o", "{out}/reach_adaptive.vtu"],
}
for _s in ("arm-hold", "contrapposto", "lifting"):
    COMMANDS["simulate_" + _s] = ["simulate", "--scenario", "{data}/Scenarios/%s.json" % _s,
                                  "--json", "-o", "{out}/sim_%s.pvd" % _s,
                                  "--csv", "{out}/sim_%s.csv" % _s]

# Keys that never compare: wall time, thread count, where the file went.
VOLATILE = {"seconds", "threads", "output", "strategy_file", "scenario"}

# The intended differences of the change being checked: (file pattern, kind, detail, reason).
# kind: "rename" (an array's new name), "split" (a packed array -> named arrays of one value),
# "removed"/"added" (an array or JSON key gone or new), "changed" (values differ on purpose).
INTENDED = [
    # Issue 14: the adaptive hold (fatigue minimization during the hold) now starts from the
    # posture the corner's query solved instead of solving the reach again from the start
    # posture; its fatigue labels change, the reached corners and their postures do not.
    ("reach_adaptive", "changed", "*",
     "the adaptive hold starts from the solved posture (was: solved again from the start)"),
    # Issue 14: one array per scalar, the text of a .vtu in Metadata_json (meshio reads no
    # String arrays), hexahedra instead of voxels (meshio reads no voxels), new point arrays.
    (".vtu", "split", ("IKQueries_Seconds_ReachableVolume_m3_BoundaryVolume_m3_Threads",
                       ("IKQueries", "ComputeTime_s", "ReachableVolume_m3", "BoundaryVolume_m3",
                        "Threads")), "one array per scalar"),
    (".vtu", "split", ("MinDepth_MaxDepth", ("MinimumDepth", "MaximumDepth")),
     "one array per scalar"),
    (".vtu", "split", ("Load_kg_HoldTime_s", ("Load_kg", "HoldTime_s")), "one array per scalar"),
    (".pvd", "split", ("Tonus_TimeStep_s_Threshold_Recovery",
                       ("Tonus", "TimeStep_s", "FatigueThreshold_MF", "RecoveryLevel_MF")),
     "one array per scalar"),
    (".vtu", "changed", "cell type", "VTK_HEXAHEDRON instead of VTK_VOXEL (meshio reads no voxels)"),
]
for _name in ("Strategy", "Chain", "Hand", "ModelName", "SegmentNames", "JointNames", "SiteNames",
              "DofNames", "HalfJointNames", "HalfJointMotions", "HalfJointGroups"):
    INTENDED.append((".vtu", "removed", _name, "the text of a .vtu is in Metadata_json"))
for _name in ("Metadata_json", "AdaptiveHold", "PointStatus", "PositionError_m"):
    INTENDED.append((".vtu", "added", _name, "new array"))
# Issue 19: the ergonomic scores of solved and held postures (JSON objects) and of the held
# postures of a reach volume (point arrays).
for _sub in ("solve", "hold"):
    for _key in ("rula", "reba"):
        INTENDED.append((_sub, "added", _key, "issue 19: RULA/REBA of the posture"))
for _name in ("RULA", "RULAActionLevel", "REBA", "REBARiskLevel"):
    INTENDED.append((".vtu", "added", _name, "issue 19: RULA/REBA of the held posture"))
# Session 13 (issue 18): corners beyond the chain's length are answered without IK (the quick
# rejects): fewer IK queries, and a rejected corner written with --unreachable has no posture
# (NaN joint angles and position error, as below the floor). No status, no reached corner.
for _cmd in ("reach", "reach_arm", "reach_adaptive"):
    INTENDED.append((_cmd + "/ik_queries", "changed", "*", "session 13: quick rejects"))
    INTENDED.append((_cmd + ".vtu", "changed", "IKQueries", "session 13: quick rejects"))
    INTENDED.append((_cmd + ".vtu", "changed", "Metadata_json",
                     "session 13: the metadata's ik_queries (quick rejects)"))
# The unreached corners of boundary leaves are written too, and --unreachable writes them all.
for _cmd in ("reach", "reach_arm"):
    for _name in ("JointAngles_deg", "PositionError_m"):
        INTENDED.append((_cmd + ".vtu", "changed", _name,
                         "session 13: a rejected (unreached) corner has no posture"))


def run(exe, out):
    os.makedirs(out, exist_ok=True)
    for name, args in COMMANDS.items():
        argv = [exe] + [a.format(out=out, data=DATA) for a in args]
        p = subprocess.run(argv, capture_output=True, text=True)
        with open(os.path.join(out, name + ".stdout"), "w") as f:
            f.write(p.stdout)
        if p.returncode != 0:
            sys.exit("%s failed (%d): %s" % (" ".join(argv), p.returncode, p.stderr))
        print("ran", name, file=sys.stderr)


class Report:
    def __init__(self, tolerance):
        self.tolerance = tolerance
        self.problems = []
        self.applied = set()
        self.compared = 0

    def number(self, where, a, b):
        self.compared += 1
        if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
            return
        if a == b:
            return
        if self.intended(where, "changed", "*"):
            return
        if self.tolerance > 0 and isinstance(a, (int, float)) and isinstance(b, (int, float)):
            if abs(a - b) <= self.tolerance * max(1.0, abs(a), abs(b)):
                return
        self.problems.append("%s: %r -> %r" % (where, a, b))

    def intended(self, where, kind, detail):
        for i, (pattern, k, d, _) in enumerate(INTENDED):
            if k == kind and d == detail and pattern in where:
                self.applied.add(i)
                return True
        return False


def compare_json(rep, where, a, b):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in VOLATILE:
                continue
            w = where + "/" + k
            if k not in b:
                if not rep.intended(where, "removed", k):
                    rep.problems.append(w + ": missing after")
            elif k not in a:
                if not rep.intended(where, "added", k):
                    rep.problems.append(w + ": new after")
            else:
                compare_json(rep, w, a[k], b[k])
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            rep.problems.append("%s: %d -> %d entries" % (where, len(a), len(b)))
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(rep, "%s[%d]" % (where, i), x, y)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and \
            not isinstance(a, bool) and not isinstance(b, bool):
        rep.number(where, float(a), float(b))
    elif a != b:
        if not rep.intended(where, "changed", str(a)):
            rep.problems.append("%s: %r -> %r" % (where, a, b))


def vtk_read(path):
    from vtkmodules.vtkIOXML import vtkXMLGenericDataObjectReader
    r = vtkXMLGenericDataObjectReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def arrays(dsa):
    out = {}
    for i in range(dsa.GetNumberOfArrays()):
        a = dsa.GetAbstractArray(i)
        vals = []
        for t in range(a.GetNumberOfTuples()):
            for c in range(a.GetNumberOfComponents()):
                v = a.GetVariantValue(t * a.GetNumberOfComponents() + c)
                vals.append(v.ToString() if v.IsString() else v.ToDouble())
        out[a.GetName()] = (a.GetNumberOfComponents(), vals)
    return out


def compare_arrays(rep, where, before, after):
    # Renames and splits first: an intended new name takes the old array's place.
    for i, (pattern, kind, detail, _) in enumerate(INTENDED):
        if pattern not in where:
            continue
        if kind == "rename":
            old, new = detail
            if old in before and new in after and old not in after:
                before[new] = before.pop(old)
                rep.applied.add(i)
        elif kind == "split":
            old, news = detail
            if old in before and all(n in after for n in news) and old not in after:
                ncomp, vals = before.pop(old)
                ntup = len(vals) // ncomp
                for c, n in enumerate(news):
                    before[n] = (1, [vals[t * ncomp + c] for t in range(ntup)])
                rep.applied.add(i)
    for name in sorted(set(before) | set(after)):
        w = "%s[%s]" % (where, name)
        if name not in after:
            if not rep.intended(where, "removed", name):
                rep.problems.append(w + ": missing after")
            continue
        if name not in before:
            if not rep.intended(where, "added", name):
                rep.problems.append(w + ": new after")
            continue
        (ca, va), (cb, vb) = before[name], after[name]
        if name in ("IKQueries_Seconds_ReachableVolume_m3_BoundaryVolume_m3_Threads",):
            va, vb = va[:1] + va[2:4], vb[:1] + vb[2:4]  # neither the seconds nor the threads
        if name in ("ComputeTime_s", "Threads", "Scenario"):
            continue
        if ca != cb or len(va) != len(vb):
            if not rep.intended(where, "changed", name):
                rep.problems.append("%s: %dx%d -> %dx%d" % (w, ca, len(va) // max(ca, 1), cb,
                                                           len(vb) // max(cb, 1)))
            continue
        bad = 0
        for k, (x, y) in enumerate(zip(va, vb)):
            if isinstance(x, str) or isinstance(y, str):
                same = x == y
            else:
                same = (x == y or (math.isnan(x) and math.isnan(y)) or
                        (rep.tolerance > 0 and
                         abs(x - y) <= rep.tolerance * max(1.0, abs(x), abs(y))))
            rep.compared += 1
            if not same:
                bad += 1
                if bad == 1:
                    first = (k, x, y)
        if bad and not (rep.intended(where, "changed", name) or
                        rep.intended(where, "changed", "*")):
            rep.problems.append("%s: %d of %d values differ (first at %d: %r -> %r)" %
                                ((w, bad, len(va)) + first))


def compare_dataset(rep, where, a, b):
    for attr in ("GetPointData", "GetCellData", "GetFieldData"):
        da, db = arrays(getattr(a, attr)()), arrays(getattr(b, attr)())
        compare_arrays(rep, "%s/%s" % (where, attr[3:]), da, db)
    if hasattr(a, "GetNumberOfPoints"):
        rep.number(where + "/points", a.GetNumberOfPoints(), b.GetNumberOfPoints())
        rep.number(where + "/cells", a.GetNumberOfCells(), b.GetNumberOfCells())
        if a.GetNumberOfPoints() == b.GetNumberOfPoints():
            for i in range(a.GetNumberOfPoints()):
                for x, y in zip(a.GetPoint(i), b.GetPoint(i)):
                    rep.number("%s/point %d" % (where, i), x, y)
        if a.GetNumberOfCells() == b.GetNumberOfCells():
            for i in range(a.GetNumberOfCells()):
                ca, cb = a.GetCell(i), b.GetCell(i)
                if ca.GetCellType() != cb.GetCellType() and \
                        not rep.intended(where, "changed", "cell type"):
                    rep.problems.append("%s/cell %d: type %d -> %d" %
                                        (where, i, ca.GetCellType(), cb.GetCellType()))
                    break


def compare_pvd(rep, where, a, b):
    import xml.etree.ElementTree as ET
    fa = [(d.get("timestep"), d.get("file")) for d in ET.parse(a).iter("DataSet")]
    fb = [(d.get("timestep"), d.get("file")) for d in ET.parse(b).iter("DataSet")]
    if [t for t, _ in fa] != [t for t, _ in fb]:
        rep.problems.append(where + ": time steps differ")
        return
    for (t, x), (_, y) in zip(fa, fb):
        compare_dataset(rep, "%s@t=%s" % (where, t),
                        vtk_read(os.path.join(os.path.dirname(a), x)),
                        vtk_read(os.path.join(os.path.dirname(b), y)))


def compare_csv(rep, where, a, b):
    la = [l for l in open(a).read().splitlines() if not l.startswith("#")]
    lb = [l for l in open(b).read().splitlines() if not l.startswith("#")]
    if la[:1] != lb[:1] and not rep.intended(where, "changed", "header"):
        rep.problems.append("%s: header %s -> %s" % (where, la[:1], lb[:1]))
    if len(la) != len(lb):
        rep.problems.append("%s: %d -> %d rows" % (where, len(la), len(lb)))
        return
    for i, (x, y) in enumerate(zip(la[1:], lb[1:])):
        for j, (u, v) in enumerate(zip(x.split(","), y.split(","))):
            try:
                rep.number("%s:%d:%d" % (where, i + 2, j), float(u), float(v))
            except ValueError:
                if u != v:
                    rep.problems.append("%s:%d: %r -> %r" % (where, i + 2, u, v))


def compare(before, after, tolerance):
    rep = Report(tolerance)
    for name in COMMANDS:
        a, b = (os.path.join(d, name + ".stdout") for d in (before, after))
        text_a, text_b = open(a).read(), open(b).read()
        if text_a.lstrip().startswith("{"):
            compare_json(rep, name, json.loads(text_a), json.loads(text_b))
    for f in sorted(os.listdir(before)):
        path_a, path_b = os.path.join(before, f), os.path.join(after, f)
        if f.endswith(".stdout") or os.path.isdir(path_a):
            continue
        if not os.path.exists(path_b):
            rep.problems.append(f + ": not written after")
        elif f.endswith((".vtp", ".vtu")):
            compare_dataset(rep, f, vtk_read(path_a), vtk_read(path_b))
        elif f.endswith(".pvd"):
            compare_pvd(rep, f, path_a, path_b)
        elif f.endswith(".csv"):
            compare_csv(rep, f, path_a, path_b)
    print("compared %d values in %d commands" % (rep.compared, len(COMMANDS)))
    for i, (pattern, kind, detail, why) in enumerate(INTENDED):
        print("intended %s %s in %s: %s [%s]" %
              (kind, detail, pattern, why, "seen" if i in rep.applied else "NOT SEEN"))
    for p in rep.problems:
        print("DIFFERENT", p)
    print("%d differences beyond the intended ones" % len(rep.problems))
    return 1 if rep.problems else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("exe")
    r.add_argument("dir")
    c = sub.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    c.add_argument("--tolerance", type=float, default=0.0)
    a = ap.parse_args()
    if a.cmd == "run":
        run(os.path.abspath(a.exe), os.path.abspath(a.dir))
        return 0
    return compare(a.before, a.after, a.tolerance)


if __name__ == "__main__":
    sys.exit(main())
