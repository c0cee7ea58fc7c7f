#!/usr/bin/env python3
"""The link decoder (core/io link.cpp) against zlib as the encoder: every preset scenario,
compressed as raw DEFLATE by Python's zlib at every level, with every strategy and window
size, as "#z=" links (and "#j=" plain ones), must decode to exactly the scenario's bytes;
each compressed link cut short must be reported as an error. (A flipped byte may decode to
other text: raw DEFLATE has no checksum; the JSON and settings checks judge that text.)
usage: link_oracle.py MAGCONE_LINK_DECODE SCENARIOS_DIR"""
import base64
import glob
import os
import subprocess
import sys
import zlib

tool, scenarios = sys.argv[1:3]


def b64url(b):
    return base64.urlsafe_b64encode(b).decode().rstrip("=")


cases = []  # (hash, expected bytes or None for "an error or those bytes")
for path in sorted(glob.glob(os.path.join(scenarios, "*.json"))):
    data = open(path, "rb").read()
    cases.append(("#j=" + b64url(data), data))
    for level in range(10):
        for strategy in (zlib.Z_DEFAULT_STRATEGY, zlib.Z_FILTERED, zlib.Z_HUFFMAN_ONLY, zlib.Z_RLE, zlib.Z_FIXED):
            for wbits in (9, 12, 15):
                c = zlib.compressobj(level, zlib.DEFLATED, -wbits, 9, strategy)
                z = c.compress(data) + c.flush()
                cases.append(("#z=" + b64url(z), data))
    # Damage: cut short at several places, one byte flipped at several places.
    z = zlib.compress(data, 9)[2:-4]  # raw DEFLATE from the zlib wrapper
    for cut in range(1, len(z), max(1, len(z) // 25)):
        cases.append(("#z=" + b64url(z[:cut]), b"?" + data))
    for at in range(0, len(z), max(1, len(z) // 25)):
        flipped = bytearray(z)
        flipped[at] ^= 0x5A
        cases.append(("#z=" + b64url(bytes(flipped)), b"*"))

out = subprocess.run([tool], input="\n".join(h for h, _ in cases) + "\n", capture_output=True, text=True, check=True).stdout
lines = out.splitlines()
if len(lines) != len(cases):
    print(f"FAIL: {len(lines)} answers for {len(cases)} links")
    sys.exit(1)
failures = exact = errors = 0
for (h, expected), line in zip(cases, lines):
    kind, _, rest = line.partition(" ")
    if expected == b"*":  # a flipped byte: an answer, whatever it is
        errors += kind == "error"
        if kind not in ("error", "json"):
            failures += 1
            print(f"FAIL: {h[:60]}... -> {line[:120]}")
    elif expected[:1] == b"?":  # cut short: an error
        if kind == "error":
            errors += 1
        else:
            failures += 1
            print(f"FAIL: truncated link {h[:60]}... was not reported: {line[:100]}")
    elif kind != "json" or base64.b64decode(rest) != expected:
        failures += 1
        print(f"FAIL: {h[:60]}... -> {line[:120]}")
    else:
        exact += 1
print(f"link oracle: {exact} links decoded exactly, {errors} damaged links reported as such, {failures} failures")
sys.exit(1 if failures else 0)
