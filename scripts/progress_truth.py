#!/usr/bin/env python3
"""How true pcl_simplex_reconstruct's progress line is: runs the tool, stamps every progress line
it draws on stderr with the time it arrived, and once the run is over compares each line's
"~N s left" with the time that was truly left.

Usage: scripts/progress_truth.py [--json OUT] -- build/bin/pcl_simplex_reconstruct IN OUT [options]

Prints, at 10, 25, 50, 75 and 90 % of the run's wall time, the iteration line drawn nearest to
that moment: its stage, share done and estimate, and the truth; the mean of |estimate - truth| /
truth over all of them; and the longest time without any line (the start-up steps, stage 0, draw
one line each as they end; the iterations at most one every 0.5 s, from 1 s on).
"""
import json
import re
import subprocess
import sys
import time

LINE = re.compile(r"\[stage (\d)\].*?(\d+) %, ~([\d.]+) s left")
ANY = re.compile(r"\[stage (\d)\]")


def main(argv):
    out_json = None
    if argv[:1] == ["--json"]:
        out_json, argv = argv[1], argv[2:]
    if argv[:1] == ["--"]:
        argv = argv[1:]
    if not argv:
        sys.exit(__doc__)
    start = time.monotonic()
    proc = subprocess.Popen(argv, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL)
    # A line is stamped with the time its first byte arrived (the tool ends a line only by
    # starting the next one with a carriage return).
    lines, stamps, buf, begun = [], [], b"", None
    while True:
        c = proc.stderr.read(1)
        if not c or c in (b"\r", b"\n"):
            text = buf.decode(errors="replace")
            if ANY.search(text):
                stamps.append(begun)
            m = LINE.search(text)
            if m:
                lines.append((begun, int(m.group(1)), int(m.group(2)), float(m.group(3))))
            buf, begun = b"", None
            if not c:
                break
        else:
            if begun is None:
                begun = time.monotonic() - start
            buf += c
    code = proc.wait()
    total = time.monotonic() - start
    if code not in (0, 3):
        sys.exit(f"the tool exited with {code}")
    print(f"run: {total:.1f} s wall, {len(stamps)} progress lines ({len(stamps) - len(lines)} of the start-up)")
    times = [0.0] + stamps + [total]
    silent = max(b - a for a, b in zip(times, times[1:]))
    rows = []
    for share in (0.1, 0.25, 0.5, 0.75, 0.9):
        if not lines:
            break
        t, stage, shown, left = min(lines, key=lambda r: abs(r[0] - share * total))
        rows.append({"at_s": round(t, 2), "stage": stage, "shown_percent": shown, "estimate_s": left,
                     "truth_s": round(total - t, 2), "true_percent": round(100 * t / total)})
        print(f"  at {t:5.1f} s ({100 * t / total:3.0f} % of the run): stage {stage}, shows {shown:3d} %, "
              f"~{left:.0f} s left; truly {total - t:.1f} s left")
    errors = [abs(left - (total - t)) / (total - t) for t, _, _, left in lines if total - t > 0.5]
    mean_error = sum(errors) / len(errors) if errors else float("nan")
    print(f"  mean |estimate - truth| / truth over the lines drawn more than 0.5 s before the end: {mean_error:.2f}")
    print(f"  longest time without a progress line: {silent:.1f} s")
    if out_json:
        with open(out_json, "w") as f:
            json.dump({"command": argv, "wall_s": round(total, 2), "lines": len(lines), "rows": rows,
                       "mean_relative_error": round(mean_error, 3), "longest_silence_s": round(silent, 2)}, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])
