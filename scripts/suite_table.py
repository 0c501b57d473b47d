#!/usr/bin/env python3
"""Tables of the benchmark suite: suite_table.py OUT RESULTS INPUT...

Reads OUT/<input>/results.csv and <method>.json (pcl_simplex_compare), reference.json
(pcl_simplex_evaluate REF -cloud points: the reference's topology and the input's distance to it),
steps.txt (steps that failed) and commit.txt for every INPUT that was run, and writes
RESULTS/suite.md: a summary table (one row per input), the full table (one row per input and
method) and the pictures RESULTS/suite_<input>.png that exist. Standard library only.
"""
import csv
import json
import os
import re
import sys

INPUTS = {
    "bunny_10": ("bunny, every 10th point",
                 "the 10 Stanford scans posed by `bun.conf`, every 10th point (`pcl_simplex_merge_scans -every 10`)",
                 "`bun_zipper.ply` (open where no scan saw the bunny, under it)"),
    "bunny_full": ("bunny, full resolution",
                   "the 10 Stanford scans posed by `bun.conf`, every point (`pcl_simplex_merge_scans`)",
                   "`bun_zipper.ply`"),
    "hand": ("hand", "`hand/hand_50k.pcd` (uniform samples of `hand.ply`)", "`hand.ply`"),
    "igea": ("Igea", "`igea/igea_50k.pcd` (uniform samples of `igea.ply`)",
             "`igea.ply` (one `tristrips` list, decoded by the evaluator)"),
    "3holes": ("3holes", "`topology/3holes_50k.pcd` (uniform samples)", "`3holes.off`"),
    "fertility": ("fertility", "`topology/fertility_50k.pcd` (uniform samples)", "`fertility.off`"),
    "fran": ("Cyberware face", "`cyberware_fran/fran_cut` decoded by `pcl_cyberware2pcd -window`: the 26,460 samples "
             "of its data window",
             "`fran.g` (VTK's triangulation of the same samples, BYU). The reference is the scan itself: an open "
             "single-view surface (the face and the front of the neck, one boundary loop), so accuracy penalises "
             "any surface a method adds where the scanner saw nothing (Poisson closes the head; pcl_simplex leaves "
             "out faces with no data near them) and completeness any part of the scan a method misses; it measures "
             "fidelity to the range data, not to the person's head"),
    "block": ("staircase block (sharp edges)",
              "synthetic: 50,000 points uniformly on a 3-step staircase block 1 x 0.6 x 0.5 (`scripts/suite_inputs.py`)",
              "the exact polyhedron (48 triangles)"),
    "comb": ("comb (thin teeth)",
             "synthetic: 50,000 points uniformly on a bar with 6 teeth 0.04 thick (3 % of the diagonal, ~5 point "
             "spacings), gaps 0.152 (`scripts/suite_inputs.py`)",
             "the exact polyhedron (140 triangles)"),
}
METHODS = [("simplex", "pcl_simplex"), ("poisson", "Poisson d8"), ("gp3", "GP3")]


def num(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if v == v else None


def milli(x, digits=3):
    v = num(x)
    if v is None:
        return "-"
    v *= 1e3
    return "%.*g" % (digits, v) if abs(v) >= 1e-3 else "< 0.001"


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def genus_cell(row):
    g, c = row.get("genus", ""), row.get("components", "")
    if c == "":
        return "-"
    return "%s (%s)" % (g if g not in ("", "undefined") else "-", c)


def count_cell(n):
    return "{:,}".format(n) if isinstance(n, int) else "-"


def reference_cell(ref):
    if not ref:
        return "-", "-"
    topo = ref.get("topology", {})
    g = topo.get("genus")
    closed = topo.get("watertight")
    what = "closed" if closed else "open (%s boundary edges)" % topo.get("boundary_edges", "?")
    text = "%s, genus %s" % (what, g if g is not None else "-")
    dist = ref.get("mean")
    return text, milli(dist)


def main():
    out, results, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    summary = ["| input | points | reference | input to reference, mean | Chamfer-L1 pcl_simplex / Poisson / GP3 "
               "| HD95 pcl_simplex / Poisson / GP3 | Chamfer-L1 ratio simplex / Poisson | time ratio simplex / Poisson "
               "(wall, median) | CPU time ratio simplex / Poisson | one thread: CPU time ratio simplex / Poisson |",
               "|---|--:|---|--:|---|---|--:|--:|--:|--:|"]
    full = ["| input | method | status | Chamfer-L1 | HD95 | normal consistency | vertices | watertight "
            "| boundary edges | non-manifold edges | self-intersecting pairs | genus (components) | time s (median) "
            "| time s (fastest) | CPU s | peak MB | one thread: time s / CPU s |",
            "|---|---|---|--:|--:|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|"]
    pictures, descriptions, notes, runs, comparisons, samples = [], [], [], set(), [], set()
    commits = {}  # "commit" or "commit (one-thread timing)" -> the inputs measured there
    spread = []  # (slowest / fastest run, input, method)
    single_runs = set()
    for name in names:
        d = os.path.join(out, name)
        if not os.path.isdir(d) or name not in INPUTS:
            continue
        label, source, reference = INPUTS[name]
        descriptions.append("- **%s**: %s; reference %s." % (label, source, reference))
        for f, what in (("commit.txt", "%s"), ("threads1.commit.txt", "%s (one-thread timing)")):
            try:
                commits.setdefault(what % open(os.path.join(d, f)).read().strip(), []).append(label)
            except OSError:
                pass
        steps = []
        try:
            steps = [s.strip() for s in open(os.path.join(d, "steps.txt")) if s.strip()]
        except OSError:
            pass
        for s in steps:
            notes.append("- %s: %s" % (label, s))
        try:
            m = re.search(r"; (\d+) samples per surface", open(os.path.join(d, "results.md")).read())
            if m:
                samples.add("{:,}".format(int(m.group(1))))
        except OSError:
            pass
        ref = load_json(os.path.join(d, "reference.json"))
        ref_text, ref_dist = reference_cell(ref)
        points = (ref or {}).get("count")
        rows, single = {}, {}
        try:
            rows = {r["method"]: r for r in csv.DictReader(open(os.path.join(d, "results.csv")))}
        except OSError:
            pass
        try:
            single = {r["method"]: r for r in csv.DictReader(open(os.path.join(d, "threads1", "results.csv")))
                      if r.get("status") == "ok"}
        except OSError:
            pass
        if not rows:
            why = steps[0] if steps else "not run"
            full.append("| %s | (all) | %s |%s" % (label, why.replace("|", "/"), " - |" * 14))
            summary.append("| %s | %s | %s | %s |%s" % (label, count_cell(points), ref_text, ref_dist, " - |" * 6))
            continue
        for m, mlabel in METHODS:
            r = rows.get(m)
            if r is None:
                full.append("| %s | %s | not run |%s" % (label, mlabel, " - |" * 14))
                continue
            ok = r.get("status") == "ok"
            runs.add(r.get("runs", "1"))
            js = load_json(os.path.join(d, m + ".json")) or {}
            note = js.get("note", "")
            status = r.get("status", "-")
            if ok and "crosses itself" in note:
                status = "ok, crosses itself"
            fastest, slowest = num(js.get("seconds_min")), num(js.get("seconds_max"))
            if ok and fastest and slowest and num(r.get("runs")) and num(r.get("runs")) > 1:
                spread.append((slowest / fastest, label, mlabel))
            one = single.get(m)
            if one:
                single_runs.add(one.get("runs", "1"))
            one_cell = "%s / %s" % (one.get("time_s") or "-", one.get("cpu_s") or "-") if one else "-"
            full.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                label, mlabel, status.replace("|", "/"), milli(r.get("chamfer_l1")), milli(r.get("hd95")),
                r.get("normal_consistency") or "-", r.get("vertices") or "-", r.get("watertight") or "-",
                r.get("boundary_edges") or "-", r.get("nonmanifold_edges") or "-",
                r.get("self_intersecting_pairs") or "-", genus_cell(r), r.get("time_s") or "-",
                "%.2f" % fastest if ok and fastest is not None else "-", r.get("cpu_s") or "-",
                "%.0f" % num(r["peak_mb"]) if num(r.get("peak_mb")) is not None else "-", one_cell))
            if m == "simplex" and "self-intersecting triangles" in note:
                notes.append("- %s, pcl_simplex: %s" % (label, note.split("; ", 1)[1] if "; " in note else note))

        def pick(key, m):
            r = rows.get(m, {})
            return num(r.get(key)) if r.get("status") == "ok" else None

        def ratio(key, table=None):
            if table is None:
                a, b = pick(key, "simplex"), pick(key, "poisson")
            else:
                a, b = (num(table.get(m, {}).get(key)) for m in ("simplex", "poisson"))
            return "%.2f" % (a / b) if a is not None and b else "-"

        if pick("chamfer_l1", "simplex") is not None and pick("chamfer_l1", "poisson"):
            comparisons.append((label, pick("chamfer_l1", "simplex"), pick("chamfer_l1", "poisson"),
                                pick("time_s", "simplex"), pick("time_s", "poisson"),
                                pick("cpu_s", "simplex"), pick("cpu_s", "poisson"), ratio("cpu_s", single)))
        three = lambda key: " / ".join(milli(pick(key, m)) if pick(key, m) is not None else "-" for m, _ in METHODS)
        summary.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            label, count_cell(points), ref_text, ref_dist,
            three("chamfer_l1"), three("hd95"), ratio("chamfer_l1"), ratio("time_s"), ratio("cpu_s"),
            ratio("cpu_s", single)))
        png = "suite_%s.png" % name
        if os.path.exists(os.path.join(results, png)):
            pictures.append((label, png))

    # Where pcl_simplex stands against Poisson, input by input (from the numbers above).
    if comparisons:
        text_cmp = ["## pcl_simplex against Poisson", ""]
        for label, a, b, ta, tb, ca, cb, one in comparisons:
            if a > b:
                line = "- %s: pcl_simplex loses, Chamfer-L1 %.2f x Poisson's (%s against %s)" % (label, a / b, milli(a), milli(b))
            else:
                line = "- %s: pcl_simplex wins, Chamfer-L1 %.2f x Poisson's (%s against %s)" % (label, a / b, milli(a), milli(b))
            if ta is not None and tb:
                line += "; wall time %.2f x Poisson's" % (ta / tb)
            if ca is not None and cb:
                line += ", CPU time %.2f x" % (ca / cb)
            if one != "-":
                line += "; on one thread, CPU time %s x" % one
            text_cmp.append(line + ".")
        text_cmp.append("")
    else:
        text_cmp = []
    spread_text = ""
    if spread:
        worst = max(spread)
        spread_text = (": the slowest of a method's runs took up to %.1f x its fastest (%s, %s)"
                       % (worst[0], worst[2], worst[1]))
    runs_text = "median of %s runs" % "/".join(sorted(runs)) if runs and runs != {"1"} else "one run"
    text = ["# Benchmark suite (`scripts/bench_suite.sh`)", "",
            "pcl_simplex with its defaults and no normals against PCL's Poisson (depth 8) and greedy projection "
            "(GP3), all three on the same input in the same run of `pcl_simplex_compare` (each method in a child "
            "process: wall time of the reconstruction, peak resident memory of the child). The peers get normals "
            "estimated and consistently oriented by Open3D (`shared/tools/normals.py`, k = 20) as the input's normal "
            "fields; pcl_simplex reads the x, y, z of the same file. "
            "**Distances (Chamfer-L1, HD95, input to reference) are in units of 1e-3 of the reference's "
            "bounding-box diagonal**, point-to-triangle, %s samples per surface, measured by the repository's "
            "evaluator. Chamfer-L1 = mean of accuracy (output to reference) and completeness (reference to output); "
            "HD95 = 95th percentile of both directions. Vertices: referenced vertices of the output triangle mesh. "
            "Wall times: %s (and the fastest run), on a 2-core machine shared with other builds, so noisy%s; "
            "CPU s is the CPU time of the method's threads (median). Under load OpenMP threads spin while they "
            "wait for a core, which inflates the CPU time of the 2-thread runs as well: the one-thread columns "
            "(every method with -threads 1, %s, a second run of the compare tool) are the steadier measure of "
            "the work each method does."
            % (" / ".join(sorted(samples)) or "-", runs_text, spread_text,
               "median of %s runs" % "/".join(sorted(single_runs)) if single_runs - {"1"} else "one run"),
            "", "## Summary", "", *summary, "", *text_cmp, "## Every method", "", *full, "",
            "GP3 runs with the compare tool's settings (search radius 2.5 x the mean nearest-neighbour spacing, "
            "mu 2.5, at most 100 neighbours): on uniformly random samples (every input but the bunny scans and the "
            "face) that radius leaves many small holes (its boundary edges and components above).", ""]
    text += ["## Inputs", "", *descriptions, ""]
    if notes:
        text += ["## Notes from the run", "", *notes, ""]
    if len(commits) <= 2 and all(len(v) == len(descriptions) for v in commits.values()):
        text += ["Measured at commit %s." % "; ".join(sorted(commits)), ""] if commits else []
    else:  # inputs measured at different commits: which where
        text += ["Measured at commit %s." % "; ".join(
            "%s: %s" % (c, " / ".join(commits[c])) for c in sorted(commits, key=lambda c: -len(commits[c]))), ""]
    if pictures:
        text += ["## Pictures (pcl_simplex | Poisson | GP3, one camera per input)", ""]
        for label, png in pictures:
            text += ["%s:" % label, "", "![%s](%s)" % (label, png), ""]
    path = os.path.join(results, "suite.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(text))
    os.replace(path + ".tmp", path)
    print("\n".join(summary))
    print("wrote", path)


if __name__ == "__main__":
    main()
