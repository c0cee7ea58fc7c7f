#!/usr/bin/env python3
"""Wasm against native speed of magcone-cli on the same scenario (the tumble preset for
DURATION simulated seconds at 100 Hz, node's start-up included): the two builds run in
turns, RUNS times each, so that both see the same machine; each run's CPU time (user +
system of the process and its threads) and wall time are measured. Prints min and median of
each and the ratio of the minima: interference only adds time, so the fastest run is the
build's speed. Fails when the CPU-time ratio exceeds MAX_RATIO; MAX_RATIO "-" asserts
nothing (the smoke run of scripts/test).
usage: cli_speed_ratio.py NATIVE_CLI WASM_CLI_JS MAX_RATIO [DURATION_S [RUNS]]"""
import os
import statistics
import subprocess
import sys
import time

native, wasm, max_ratio = sys.argv[1:4]
duration = float(sys.argv[4]) if len(sys.argv) > 4 else 12000.0
runs = int(sys.argv[5]) if len(sys.argv) > 5 else 3
args = ["run", "--preset", "tumble", "--set", f"duration_s={duration:g}", "--quiet"]
commands = {"native": [native] + args, "Wasm under node": ["node", "--no-experimental-fetch", wasm] + args}


def measure(cmd):
    before = os.times()
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = os.times()
    return after.children_user - before.children_user + after.children_system - before.children_system, wall


cpu = {k: [] for k in commands}
wall = {k: [] for k in commands}
for _ in range(runs):
    for name, cmd in commands.items():
        c, w = measure(cmd)
        cpu[name].append(c)
        wall[name].append(w)
steps = int(duration * 100)
for name in commands:
    print(f"{name}: CPU min {min(cpu[name]):.2f} s, median {statistics.median(cpu[name]):.2f} s "
          f"({steps / min(cpu[name]) / 1e6:.2f} M steps/s); wall min {min(wall[name]):.2f} s, "
          f"median {statistics.median(wall[name]):.2f} s")
ratio = min(cpu["Wasm under node"]) / min(cpu["native"])
wall_ratio = min(wall["Wasm under node"]) / min(wall["native"])
target = "no target" if max_ratio == "-" else f"target <= {float(max_ratio):g}"
print(f"magcone-cli run, tumble, {steps} steps, {runs} runs each: Wasm/native CPU-time ratio {ratio:.2f} "
      f"(wall {wall_ratio:.2f}; {target})")
sys.exit(0 if max_ratio == "-" or ratio <= float(max_ratio) else 1)
