#!/usr/bin/env python3
"""Does the hard iron's 3-sigma hold on the live tests' board? (docs/soft-iron.md)

The board of tests/live/simulate.py (a rest, then a tumble, a known hard iron and a 3 % soft
iron, the readings quantised as MotionCal's counts), written as a generic CSV at its ideal
sample times, with the device profile that states its numbers, replayed by magcone-cli with
the soft iron taken as white noise (filter.soft_iron_estimate=false), as a constant the filter
considers (soft_iron_consider=true) and learnt (soft_iron_estimate=true: what the profile's
soft_iron_calibrated=false chooses); and the same board without its soft iron. Prints, for
each, the hard iron's error and 3-sigma when the calibration verdict first holds (rank 6 and
every axis's 3-sigma within 1 uT, as `replay --calibration` and the live run decide) and at
the end, with the largest error on an axis in units of that axis's sigma.

usage: tests/live/board_trust.py MAGCONE_CLI [SECONDS] [SEEDS] [--check] [--pause]
  --pause: the board stops sending for 1 s at 5.5 s, as the live tests' messy stream does
  (simulate.live_stream), its samples left out (the replay sees a gap)
  --check: exit 1 unless the white-noise filter ends over-confident on the soft-iron board
  (an axis beyond 5 sigma) and the considered and learnt ones end within 3 sigma on every board.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import simulate  # noqa: E402

BOUND_UT = 1.0


def board_csv(path, seconds, seed, soft, pause=False):
    samples = simulate.live_board(seconds, seed=seed, soft_iron=soft)
    if pause:
        samples = [s for s in samples if not 5.5 <= s[0] < 6.5]
    with open(path, "w") as f:
        f.write("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT\n")
        for t, g, a, m in samples:
            f.write(",".join(repr(v) for v in (t, *g, *a, *(round(c * 10) / 10 for c in m))) + "\n")


MODES = {"white": ["--set", "filter.soft_iron_estimate=false"],
         "constant": ["--set", "filter.soft_iron_estimate=false", "--set", "filter.soft_iron_consider=true"],
         "learnt": ["--set", "filter.soft_iron_estimate=true"]}


def replay(cli, csv_path, profile, mode, out):
    subprocess.run([cli, "replay", csv_path, "--format", "generic", "--device", profile, "--quiet", "--csv", out] +
                   MODES[mode], check=True)
    rows = list(csv.DictReader(open(out)))
    truth = simulate.LIVE_HARD_IRON_BODY_UT

    def state(r):
        err = [float(r[f"dT_est_{a}_uT"]) - truth[i] for i, a in enumerate("xyz")]
        s3 = [float(r[f"dT_3sigma_{a}_uT"]) for a in "xyz"]
        z = max(abs(e) / (s / 3.0) if s > 0 else math.inf for e, s in zip(err, s3))
        return float(r["t_s"]), math.hypot(*err), max(s3), z

    first = next((state(r) for r in rows if int(r["obs_rank"]) == 6 and
                  max(float(r[f"dT_3sigma_{a}_uT"]) for a in "xyz") <= BOUND_UT), None)
    return first, state(rows[-1])


def main():
    args = [a for a in sys.argv[1:] if a not in ("--check", "--pause")]
    check, pause = "--check" in sys.argv, "--pause" in sys.argv
    if not args:
        sys.exit(__doc__)
    cli = args[0]
    seconds = float(args[1]) if len(args) > 1 else 30.0
    seeds = [int(s) for s in args[2].split(",")] if len(args) > 2 else [7, 1, 2]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        profile = os.path.join(d, "simulated-board.json")
        json.dump(simulate.LIVE_DEVICE_PROFILE, open(profile, "w"))
        print(f"{'board':<12} {'soft iron':<9} {'seed':>4} | {'first resolved: t s':>19} {'err uT':>6} {'3s uT':>5} "
              f"{'max z':>5} | {'end: err uT':>11} {'3s uT':>5} {'max z':>5}")
        for soft in (True, False):
            for seed in seeds:
                path = os.path.join(d, f"board-{seed}.csv")
                board_csv(path, seconds, seed, soft, pause)
                for mode in MODES:
                    first, end = replay(cli, path, profile, mode, os.path.join(d, "out.csv"))
                    f = (f"{first[0]:19.2f} {first[1]:6.2f} {first[2]:5.2f} {first[3]:5.1f}" if first
                         else f"{'never':>19} {'':6} {'':5} {'':5}")
                    print(f"{'3 % soft' if soft else 'no soft':<12} {mode:<9} {seed:>4} | "
                          f"{f} | {end[1]:11.2f} {end[2]:5.2f} {end[3]:5.1f}")
                    if mode != "white" and end[3] > 3.0:
                        failures.append(f"seed {seed}: the soft iron {mode} ends {end[3]:.1f} sigma off")
                    if soft and mode == "white" and end[3] < 5.0:
                        failures.append(f"seed {seed}: the white-noise model ends within {end[3]:.1f} sigma "
                                        "(docs/soft-iron.md says it is over-confident)")
    if check:
        for f in failures:
            print("FAIL " + f)
        sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
