#!/usr/bin/env python3
"""web/tools/site.py (scripts/site, scripts/serve) on a made-up page, lessons and data folder:
the site holds the page and, gzip-compressed, exactly the recordings the lessons and the
picker name that the data folder has (a folder's CSVs together, the licence of their top
folder beside them), each unpacking to its source's bytes; the page lists them with their
sizes; a named recording the folder lacks is left out and reported; a second run rewrites
nothing, and a recording no longer named is removed; a missing page, a page without the
placeholder and a name outside the data folder are refused.
usage: test_site.py SITE_PY"""
import gzip
import json
import os
import subprocess
import sys
import tempfile

from checks import check, finish

site_py = sys.argv[1]



def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def run(*args):
    return subprocess.run([sys.executable, site_py, *args], capture_output=True, text=True)


def manifest(out):
    with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
        html = f.read()
    start = html.index("window.magconeSite = ") + len("window.magconeSite = ")
    return json.loads(html[start:html.index(";", start)])


with tempfile.TemporaryDirectory() as d:
    web, data, lessons, out = (os.path.join(d, x) for x in ("web", "data", "lessons", "out"))
    write(os.path.join(web, "index.html"), "<script>window.magconeSite = /*MAGCONE_SITE*/null;</script>")
    for f in ("magcone.js", "magcone.wasm", "serial.js"):
        write(os.path.join(web, f), f"contents of {f}")
    write(os.path.join(web, "Makefile"), "build files stay out")
    trial = "t_s,gyr_x_rad_s\n" + "".join(f"{i * 0.0035:.6f},0.001\n" for i in range(2000))
    write(os.path.join(data, "broad", "33_trial.csv"), trial)
    write(os.path.join(data, "broad", "LICENSE_CC-BY-4.0.txt"), "CC BY 4.0")
    write(os.path.join(data, "broad", "99_not_named.csv"), "t_s\n0\n")
    write(os.path.join(data, "sunsided", "sphere", "imu_raw.csv"), "t_s,acc_x_g\n0,1\n")
    write(os.path.join(data, "sunsided", "sphere", "mag_raw.csv"), "t_s,mag_x_gauss\n0,0.2\n")
    write(os.path.join(lessons, "a.json"), json.dumps({"steps": [
        {"setup": {"replay": {"file": "broad/33_trial.csv"}}}, {"setup": {"preset": "static"}},
        {"setup": {"replay": {"file": "broad/40_absent.csv"}}}]}))
    picker = os.path.join(d, "picker.txt")
    write(picker, "# comment\nsunsided/sphere\nbroad/33_trial.csv  # twice: once in the site\n")

    r = run(web, out, "--data", data, "--lessons", lessons, "--picker", picker)
    check("site.py runs", r.returncode == 0, r.stderr)
    check("the absent recording is reported", "broad/40_absent.csv: not in" in r.stdout, r.stdout)
    m = manifest(out)
    names = [e["name"] for e in m["recordings"]]
    check("the lessons' and the picker's recordings, once each, the absent one left out",
          names == ["broad/33_trial.csv", "sunsided/sphere"], names)
    broad = m["recordings"][0]
    check("a file's entry", broad["files"] == [{"path": "broad/33_trial.csv", "bytes": len(trial),
                                               "gz_bytes": os.path.getsize(os.path.join(out, "recordings", "broad", "33_trial.csv.gz"))}],
          broad)
    check("its folder's licence", broad["licences"] == ["broad/LICENSE_CC-BY-4.0.txt"], broad)
    check("the licence file is there", os.path.isfile(os.path.join(out, "recordings", "broad", "LICENSE_CC-BY-4.0.txt")))
    with gzip.open(os.path.join(out, "recordings", "broad", "33_trial.csv.gz"), "rt") as f:
        check("the trial unpacks to its source", f.read() == trial)
    check("compressed", os.path.getsize(os.path.join(out, "recordings", "broad", "33_trial.csv.gz")) < len(trial) / 3)
    sph = m["recordings"][1]
    check("a sunsided folder is its two CSVs", [f["path"] for f in sph["files"]] == ["sunsided/sphere/imu_raw.csv",
                                                                                    "sunsided/sphere/mag_raw.csv"], sph)
    check("the module's size for the page's progress", m["page"] == {"magcone.wasm": len("contents of magcone.wasm")}, m.get("page"))
    check("an unnamed recording stays out", not os.path.exists(os.path.join(out, "recordings", "broad", "99_not_named.csv.gz")))
    for f in ("magcone.js", "magcone.wasm", "serial.js"):
        with open(os.path.join(out, f)) as fh:
            check(f"{f} copied", fh.read() == f"contents of {f}")
    check("nothing but the page", not os.path.exists(os.path.join(out, "Makefile")))

    mtime = os.stat(os.path.join(out, "recordings", "broad", "33_trial.csv.gz")).st_mtime_ns
    r = run(web, out, "--data", data, "--lessons", lessons, "--picker", picker)
    check("a second run writes no recording again", "0 files written" in r.stdout and
          os.stat(os.path.join(out, "recordings", "broad", "33_trial.csv.gz")).st_mtime_ns == mtime, r.stdout)
    r = subprocess.run([sys.executable, os.path.abspath(site_py), os.path.relpath(web, d), os.path.relpath(out, d), "--data",
                        data, "--lessons", lessons, "--picker", picker], capture_output=True, text=True, cwd=d)
    check("OUT_DIR spelt otherwise: nothing written again, nothing lost", r.returncode == 0 and "0 files written" in r.stdout and
          os.path.isfile(os.path.join(out, "recordings", "broad", "33_trial.csv.gz")), r.stdout + r.stderr)
    write(picker, "broad/33_trial.csv\n")
    r = run(web, out, "--data", data, "--lessons", lessons, "--picker", picker)
    check("a recording no longer named is removed",
          not os.path.exists(os.path.join(out, "recordings", "sunsided", "sphere", "imu_raw.csv.gz")) and
          [e["name"] for e in manifest(out)["recordings"]] == ["broad/33_trial.csv"], r.stdout)

    r = run(web, out, "--data", os.path.join(d, "nowhere"), "--lessons", lessons, "--picker", picker)
    check("no data folder: a site with no recordings, said so", r.returncode == 0 and "no recordings folder" in r.stdout and
          manifest(out)["recordings"] == [], r.stdout + r.stderr)
    write(os.path.join(d, "bad_picker.txt"), "../etc/passwd\n")
    r = run(web, out, "--data", data, "--lessons", lessons, "--picker", os.path.join(d, "bad_picker.txt"))
    check("a name outside the data folder is refused", r.returncode != 0 and "not a path under the data folder" in r.stderr, r.stderr)
    write(os.path.join(d, "web2", "index.html"), "<p>no placeholder</p>")
    for f in ("magcone.js", "magcone.wasm"):
        write(os.path.join(d, "web2", f), "x")
    r = run(os.path.join(d, "web2"), out, "--data", data, "--lessons", lessons, "--picker", picker)
    check("a page without the placeholder is refused", r.returncode != 0 and "placeholder" in r.stderr, r.stderr)
    r = run(os.path.join(d, "nothing"), out, "--data", data, "--lessons", lessons, "--picker", picker)
    check("a missing page is refused by name", r.returncode != 0 and "index.html is missing" in r.stderr, r.stderr)

finish("site.py")
