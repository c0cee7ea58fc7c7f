#!/usr/bin/env python3
"""Native and Wasm give the same numbers: runs magcone-cli (native) and magcone-cli.js
(Wasm, under node) on every preset, compares every number of the summary JSON and every
sample of the time series (--csv), prints the largest differences and fails above the
tolerance. Differences are |a - b| / max(1, |b|), the golden tests' measure.

usage: native_vs_wasm.py NATIVE_CLI WASM_CLI_JS SCENARIO_DIR TOLERANCE
"""
import csv, json, math, os, subprocess, sys, tempfile


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"native_vs_wasm: {' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")


def diff(a, b):
    return abs(a - b) / max(1.0, abs(b))


def walk(got, want, path, out):
    if isinstance(want, bool) or isinstance(want, str) or want is None:
        if got != want:
            out.append((math.inf, path, got, want))
    elif isinstance(want, (int, float)):
        out.append((diff(float(got), float(want)), path, got, want))
    elif isinstance(want, dict):
        for k, v in want.items():
            if k in ("wall_time_s",) or k.startswith("unobservable_directions"):
                continue  # timing; any basis of a null space of dimension > 1 is right
            walk(got.get(k), v, f"{path}.{k}", out)
    elif isinstance(want, list):
        if len(got) != len(want):
            out.append((math.inf, path + " length", len(got), len(want)))
        for i, (g, w) in enumerate(zip(got, want)):
            walk(g, w, f"{path}[{i}]", out)


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    native, wasm, scen_dir, tol = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    node = ["node", "--no-experimental-fetch", wasm]
    worst_all, samples, numbers, identical = [], 0, 0, 0
    with tempfile.TemporaryDirectory() as tmp:
        for f in sorted(os.listdir(scen_dir)):
            if not f.endswith(".json"):
                continue
            name, path = f[:-5], os.path.join(scen_dir, f)
            outs = {}
            for tag, cmd in (("native", [native]), ("wasm", node)):
                s, c = os.path.join(tmp, f"{name}.{tag}.json"), os.path.join(tmp, f"{name}.{tag}.csv")
                run(cmd + ["run", path, "--quiet", "--summary", s, "--csv", c])
                with open(c) as fc:
                    outs[tag] = (json.load(open(s)), list(csv.reader(fc)))
            found = []
            walk(outs["wasm"][0], outs["native"][0], name, found)
            (wh, *wrows), (nh, *nrows) = outs["wasm"][1], outs["native"][1]
            if wh != nh or len(wrows) != len(nrows):
                found.append((math.inf, f"{name}.csv shape", len(wrows), len(nrows)))
            for r, (wr, nr) in enumerate(zip(wrows, nrows)):
                for col, (wv, nv) in enumerate(zip(wr, nr)):
                    try:
                        found.append((diff(float(wv), float(nv)), f"{name}.csv row {r + 1} {nh[col]}", wv, nv))
                    except ValueError:
                        if wv != nv:
                            found.append((math.inf, f"{name}.csv row {r + 1} {nh[col]}", wv, nv))
            samples += len(nrows)
            numbers += len(found)
            worst = max(found)
            exact = sum(1 for d in found if d[0] == 0.0)
            identical += exact
            print(f"{name}: {len(nrows)} samples, {len(found)} numbers, {exact} identical, "
                  f"largest difference {worst[0]:.2e} at {worst[1]} (wasm {worst[2]}, native {worst[3]})")
            worst_all.append(worst)
    worst = max(worst_all)
    print(f"all presets: {numbers} numbers over {samples} samples, {100.0 * identical / numbers:.1f} % identical; "
          f"largest difference {worst[0]:.2e} "
          f"(tolerance {tol:.0e}) at {worst[1]}")
    if worst[0] > tol:
        sys.exit(f"native_vs_wasm: native and Wasm differ by {worst[0]:.2e} > {tol:.0e} at {worst[1]}")


if __name__ == "__main__":
    main()
