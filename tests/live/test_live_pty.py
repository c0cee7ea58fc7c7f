#!/usr/bin/env python3
"""The live run end to end (issue 21's "done when"): a pseudo-terminal stands in for a board
running a MotionCal sketch; the test plays a simulated tumble with a known hard iron AND soft
iron into its master side as Raw: lines at 100 Hz in real time (simulate.live_board: 3 s at
rest first, for the gyro bias and the noise; the magnetometer in 0.1 uT counts), and on the
other end `magcone --headless --serial PATH --summary OUT.json --record OUT.csv --device
PROFILE` runs the lab's live run. The device profile is the simulated board's own facts
(simulate.LIVE_DEVICE_PROFILE: its noise, bias and soft iron), as a user would state theirs.
Three sessions at once, each on its own terminal (about 21 s):
  clean   the lines alone; magcone stops after --seconds and sends the calibration
          (--send-calibration), which the test reads back from the terminal, checks with the
          sketches' own CRC and layout (simulate.receive_calibration) and echoes as Cal1:/Cal2:
          lines, as a sketch does;
  messy   the same over 20 s with a banner, garbage and broken lines of every kind, a line cut
          across two writes and a 1 s pause of the board mixed in (it moves on meanwhile);
  unplug  5 s of lines, then the terminal hangs up: the run ends with the hang-up's message
          and keeps what was recorded.
For clean and messy: the hard iron within 0.5 uT, changing_axis, the lines skipped by reason,
and the recorded CSV replayed by magcone-cli with the sidecar settings gives the live run's
estimate (the same numbers), and magcone-cli replay --calibration writes the calibration sent.
Then 8 other noise draws of each board, replayed offline, hold the same 0.5 uT bound.
usage: test_live_pty.py MAGCONE MAGCONE_CLI WORKDIR"""
import fcntl
import json
import math
import os
import subprocess
import sys
import threading
import time
import tty

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import simulate  # noqa: E402

magcone, cli, work = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
failures = []
lock = threading.Lock()


def check(ok, what):
    with lock:
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if not ok:
            failures.append(what)


def open_pty():
    master, slave = os.openpty()
    tty.setraw(slave)
    flags = fcntl.fcntl(master, fcntl.F_GETFL)
    fcntl.fcntl(master, fcntl.F_SETFL, flags | os.O_NONBLOCK)  # a writer must never block
    return master, slave, os.ttyname(slave)


def write_some(fd, data, timeout_s=1.0):
    """Writes data, giving up after timeout_s (nobody reads once magcone has gone)."""
    view, deadline = memoryview(data), time.monotonic() + timeout_s
    while view and time.monotonic() < deadline:
        try:
            view = view[os.write(fd, view):]
        except BlockingIOError:
            time.sleep(0.001)
        except OSError:
            return


def read_available(fd):
    try:
        return os.read(fd, 4096)
    except (BlockingIOError, OSError):
        return b""


PAUSE_AT_S = 5.5  # the messy board's 1 s pause, in its tumble
profile = os.path.join(work, "simulated-board.json")
json.dump(simulate.LIVE_DEVICE_PROFILE, open(profile, "w"), indent=2)


class Session(threading.Thread):
    def __init__(self, name, mess=False, stream_s=16.0, seconds=15.0, unplug=False):
        super().__init__()
        self.name_, self.mess, self.stream_s, self.seconds, self.unplug = name, mess, stream_s, seconds, unplug
        self.summary = os.path.join(work, name + ".json")
        self.csv = os.path.join(work, name + ".csv")
        self.sent = 0
        self.packet = None
        self.rc, self.out, self.err = None, "", ""

    def run(self):
        for f in (self.summary, self.csv):
            if os.path.exists(f):
                os.remove(f)
        master, slave, path = open_pty()
        args = [magcone, "--headless", "--serial", path, "--summary", self.summary, "--record", self.csv,
                "--device", profile]
        if not self.unplug:
            args += ["--seconds", str(self.seconds), "--send-calibration"]
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(0.5)  # magcone opens the terminal; then the test's own slave end may go
        os.close(slave)
        received = b""

        def take():
            nonlocal received
            received += read_available(master)
            if self.packet is None and len(received) >= 68:
                self.packet = received[:68]
                # The sketch stores it and echoes what it stored (3 and 4 decimals).
                offsets, hard, field, soft = simulate.receive_calibration(self.packet)
                write_some(master, simulate.cal_lines(offsets, hard, field, soft).encode())

        events = simulate.live_stream(simulate.live_board(self.stream_s), mess=self.mess, pause_at_s=PAUSE_AT_S)
        start, slot = time.monotonic(), 0
        for e in events:
            if p.poll() is not None:
                break
            if e[0] == "pause":  # the board sends nothing for a while
                time.sleep(e[1])
                start += e[1]
                continue
            if e[0] == "bytes":
                write_some(master, e[1])
                continue
            delay = start + slot * 0.01 - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            if e[0] == "cut":
                write_some(master, e[1])
                time.sleep(0.03)
                write_some(master, e[2])
            else:
                write_some(master, e[1])
            self.sent += 1
            slot += 1
            take()
        if self.unplug:
            write_some(master, b"Raw:0,0,81")  # cut by the hang-up
            time.sleep(0.1)
            os.close(master)
        else:
            deadline = time.monotonic() + 20
            while p.poll() is None and time.monotonic() < deadline:
                take()
                time.sleep(0.005)
            take()
            os.close(master)
        try:
            self.out, self.err = p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            self.out, self.err = p.communicate()
        self.rc = p.returncode


t0 = time.monotonic()
# The messy run is longer: the 1 s pause is an unmeasured turn, after which the filter knows
# nothing of T in body axes any more (filter.gap_s) and learns it again.
sessions = {"clean": Session("clean"), "messy": Session("messy", mess=True, stream_s=21.0, seconds=20.0),
            "unplug": Session("unplug", stream_s=5.0, unplug=True)}
for s in sessions.values():
    s.start()
for s in sessions.values():
    s.join()
print(f"(the three sessions took {time.monotonic() - t0:.1f} s)")

truth = simulate.LIVE_HARD_IRON_BODY_UT
truth_sensor = simulate.z_up(truth)


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def csv_rows(path):
    return [r.split(",") for r in open(path).read().splitlines()[1:]]


for name in ("clean", "messy"):
    s = sessions[name]
    check(s.rc == 0, f"{name}: magcone exits 0 ({s.rc}; {s.err.strip()})")
    if not os.path.exists(s.summary):
        check(False, f"{name}: the summary was written")
        continue
    j = json.load(open(s.summary))
    live = j["live"]
    est = j["hard_iron_est_uT"]
    err = distance(est, truth)
    check(err < 0.5, f"{name}: hard iron [{est[0]:.2f} {est[1]:.2f} {est[2]:.2f}] uT is within 0.5 uT of the truth {truth} "
                     f"({err:.3f} uT; 3-sigma {[round(v, 2) for v in j['hard_iron_3sigma_uT']]})")
    check(j["dominant_case"] == "changing_axis", f"{name}: the run reads {j['dominant_case']}")
    check(live["calibration_verdict"]["resolved"], f"{name}: the split is resolved ({live['calibration_verdict']['text']})")
    check(j["device_profile"] == "simulated-board", f"{name}: the device profile used ({j['device_profile']})")
    g = j["gyro_bias"]
    check(g["rest_period_found"] and 0.0 <= g["rest_from_s"] and g["rest_to_s"] <= simulate.LIVE_REST_S,
          f"{name}: the gyro bias from within the board's {simulate.LIVE_REST_S} s rest "
          f"({g.get('rest_from_s', float('nan')):.2f}-{g.get('rest_to_s', float('nan')):.2f} s)")
    bias_deg = g["bias_deg_s"]
    want_bias = (0.4, -0.3, 0.25)  # the board's, in FRD (its counts carry it in the board's axes)
    check(distance(bias_deg, want_bias) < 0.08, f"{name}: the bias {[round(v, 3) for v in bias_deg]} deg/s is the board's {want_bias}")
    skipped = live["lines"]["skipped"]
    want = {r: 0 for r in skipped}
    if s.mess:
        want.update(simulate.messy_skipped())
    check(skipped == want, f"{name}: lines skipped by reason {skipped}")
    check(live["lines"]["text_lines"] == (3 if s.mess else 0), f"{name}: text lines {live['lines']['text_lines']}")
    check(live["lines"]["gaps"] == (1 if s.mess else 0), f"{name}: gaps {live['lines']['gaps']} (the 1 s pause)")
    check(live["ended"].startswith(f"after {s.seconds:g} s") and not live["ended_by_device"],
          f"{name}: stopped by --seconds ({live['ended']})")
    rows = csv_rows(s.csv)
    check(len(rows) == live["recorded_samples"] == j["imu_samples"] and 0 < s.sent - len(rows) < 300,
          f"{name}: the CSV holds the {len(rows)} samples the run took ({s.sent} sent)")
    if s.mess:
        steps = [float(b[0]) - float(a[0]) for a, b in zip(rows, rows[1:])]
        check(0.9 < max(steps) < 1.5, f"{name}: the pause is a gap of {max(steps):.2f} s in the recording")
    # The recording replays to the live run's estimate, with the settings it ran with.
    side = live["settings_file"]
    r = subprocess.run([cli, "replay", s.csv, "--format", "generic", "--device", profile, "--settings", side, "--summary", "-",
                        "--quiet"], capture_output=True, text=True)
    check(r.returncode == 0, f"{name}: magcone-cli replays the recording ({r.stderr.strip()})")
    if r.returncode == 0:
        k = json.loads(r.stdout)
        same = all(k[key] == j[key] for key in ("hard_iron_est_uT", "hard_iron_3sigma_uT", "samples", "dominant_case",
                                                "nis_mean", "observability_rank_max", "field_magnitude_est_uT"))
        check(same, f"{name}: its replay gives the same estimate ({k['hard_iron_est_uT']} against {est})")
        settings = json.load(open(side))
        check(settings["magnetometer_delay"]["estimate"] is False and settings["gyro_bias"]["mode"] == "window" and
              settings["nominal_gyro_dt_s"] > 0, f"{name}: the sidecar fixes the bias window, the lag and the intervals")
        # magcone-cli replay --calibration on the recording: the calibration the run sent.
        cal_path = os.path.join(work, name + "-calibration.json")
        r = subprocess.run([cli, "replay", s.csv, "--format", "generic", "--device", profile, "--settings", side, "--quiet",
                            "--calibration", cal_path], capture_output=True, text=True)
        cal = json.load(open(cal_path)) if r.returncode == 0 and os.path.exists(cal_path) else None
        check(cal is not None and cal["hard_iron_body_uT"] == j["hard_iron_est_uT"] and
              cal["hard_iron_sensor_uT"] == live["calibration"]["hard_iron_sensor_uT"],
              f"{name}: magcone-cli replay --calibration writes the run's calibration ({r.stderr.strip()})")
        if s.mess:
            # Before the tumble the split is not resolved: no calibration, a message, exit 1.
            r = subprocess.run([cli, "replay", s.csv, "--format", "generic", "--device", profile, "--settings", side,
                                "--quiet", "--t-to", "4", "--calibration", cal_path + ".early"], capture_output=True, text=True)
            check(r.returncode == 1 and "not resolved" in r.stderr and not os.path.exists(cal_path + ".early"),
                  f"{name}: replayed to 4 s only, no calibration is written ({r.returncode}: {r.stderr.strip()})")
    # The calibration read back from the terminal.
    if s.packet is None:
        check(False, f"{name}: the calibration packet arrived")
        continue
    try:
        offsets, hard, field, soft = simulate.receive_calibration(s.packet)
        check(True, f"{name}: the packet's signature and CRC-16 are the sketches'")
    except AssertionError as e:
        check(False, f"{name}: the packet: {e}")
        continue
    want_sensor = simulate.z_up(est)
    check(distance(hard, want_sensor) < 1e-4, f"{name}: it carries the run's hard iron in the board's axes {[round(v, 3) for v in hard]}")
    check(distance(hard, truth_sensor) < 0.5, f"{name}: within 0.5 uT of the board's true hard iron {truth_sensor}")
    # The filter learnt the soft iron (raw readings): the packet's is W^-1 of its model
    # m = W T + dT, the board's own W (simulate.LIVE_SOFT_IRON_BODY, in its axes) up to the
    # common scale that no reading fixes without the |T| = B aid.
    board_w = [[c * r * simulate.LIVE_SOFT_IRON_BODY[i][k] for k, c in enumerate((1, -1, -1))]
               for i, r in enumerate((1, -1, -1))]
    scale = sum(soft[4 * i] for i in range(3)) / sum(board_w[i][i] for i in range(3))
    worst = max(abs(soft[3 * i + k] - scale * board_w[i][k]) for i in range(3) for k in range(3))
    check(j["soft_iron_learnt"] and worst < 0.005 and abs(scale - 1.0) < 0.1,
          f"{name}: the packet's soft iron is the board's up to a scale of {scale:.3f} (worst entry off by {worst:.4f})")
    check(abs(field - j["field_magnitude_est_uT"]) < 1e-3 and offsets == [0.0] * 6,
          f"{name}: the field {field:.2f} uT, zero offsets")
    sent = live["calibration_sent"]
    check(sent is not None and sent["confirmed"], f"{name}: the sketch's echo confirmed it ({sent and sent['confirmed']})")

# Margin over draws: the same board with other noise seeds, its counts as a recording stamped at
# 100 Hz (the messy one with its 1 s pause as a gap), replayed with the settings the clean live
# run fixed (its rest window, R, lag and intervals). One live draw within 0.5 uT could be luck;
# every one of these must be, too.
def sweep(kind, seconds, gap):
    side = json.load(open(sessions["clean"].summary))["live"]["settings_file"]
    errors = []
    for seed in range(1, 9):
        path = os.path.join(work, f"{kind}-seed-{seed}.csv")
        with open(path, "w") as f:
            f.write("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT\n")
            for k, sample in enumerate(simulate.live_board(seconds, seed=seed)):
                if gap and PAUSE_AT_S - 0.005 <= sample[0] < PAUSE_AT_S + 1.0 - 0.005:
                    continue
                w, a, m = simulate.decoded(simulate.raw_counts(sample))
                f.write(",".join(repr(v) for v in (k * 0.01, *w, *a, *m)) + "\n")
        r = subprocess.run([cli, "replay", path, "--format", "generic", "--device", profile, "--settings", side, "--summary",
                            "-", "--quiet"], capture_output=True, text=True)
        if r.returncode != 0:
            check(False, f"{kind} seed {seed}: magcone-cli replays the board's recording ({r.stderr.strip()})")
            continue
        k = json.loads(r.stdout)
        errors.append(distance(k["hard_iron_est_uT"], truth))
        if k["dominant_case"] != "changing_axis":
            check(False, f"{kind} seed {seed}: the run reads {k['dominant_case']}")
    check(len(errors) == 8 and max(errors) < 0.5, f"8 other draws of the {kind} board ({seconds:g} s): hard iron error " +
          f"mean {sum(errors) / max(1, len(errors)):.3f} uT, worst {max(errors, default=float('nan')):.3f} uT (< 0.5)")


if os.path.exists(sessions["clean"].summary):
    sweep("clean", 15.0, False)
    sweep("paused", 20.0, True)

s = sessions["unplug"]
check(s.rc == 0, f"unplug: magcone exits 0 when the device goes ({s.rc}; {s.err.strip()})")
if os.path.exists(s.summary):
    j = json.load(open(s.summary))
    live = j["live"]
    check(live["ended_by_device"] and "hung up" in live["ended"], f"unplug: the run ended with the hang-up's message ({live['ended']})")
    rows = csv_rows(s.csv)
    check(len(rows) == s.sent == live["recorded_samples"], f"unplug: all {s.sent} samples sent are recorded ({len(rows)})")
    check(live["lines"]["skipped"]["incomplete"] == 1, "unplug: the line cut by the hang-up is counted as incomplete")
    check(j["imu_samples"] == len(rows), f"unplug: the run replayed them all ({j['imu_samples']})")
else:
    check(False, "unplug: the summary was written")

print(f"{len(failures)} failure(s)" if failures else "all live run checks hold")
sys.exit(1 if failures else 0)
