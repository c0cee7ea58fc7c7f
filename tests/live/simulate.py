"""A board running a MotionCal sketch, simulated: a tumble with a known hard iron (and soft
iron), its readings as MotionCal's Raw: counts in the board's sensor axes (z up: FRD =
(x, -y, -z)), as NXPMotionSense's CalibrateSensors sketch prints them. Also MotionCal's
packet CRC and layout, written here from the sketches' receiving code (an oracle independent
of magcone's C++). Used by the live tests (tests/live)."""
import math
import random
import struct

G = 9.80665


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def rotate_t(q, v):
    """C^T v for C = R(q) (nav <- body): a nav vector in body axes."""
    w, x, y, z = q
    r = qmul(qmul((w, -x, -y, -z), (0.0, *v)), q)
    return r[1:]


def z_up(v):
    return (v[0], -v[1], -v[2])


def tumble(seconds, rate_hz=100.0, hard_iron_body_uT=(25.0, -15.0, 35.0), soft_iron_body=None, seed=5,
           field_uT=50.0, inclination_deg=66.0, rest_s=0.0, gyro_bias_deg_s=(0.0, 0.0, 0.0), gyro_noise_deg_s=0.0,
           accel_noise_m_s2=0.0, mag_noise_uT=0.0):
    """Samples (t_s, gyro_body_rad_s, accel_body_m_s2, mag_body_uT) of a tumble in FRD, after
    rest_s at rest, the magnetometer m = W^-1 (C^T B) + b when a soft iron W is given (the
    device's distortion: what soft_iron W corrects); the gyro reads the rate plus a constant
    bias, and each sensor its white noise (seeded)."""
    rng = random.Random(seed)
    incl = math.radians(inclination_deg)
    field = (field_uT * math.cos(incl), 0.0, field_uT * math.sin(incl))
    q = (1.0, 0.0, 0.0, 0.0)
    dt = 1.0 / rate_hz
    bias = tuple(math.radians(b) for b in gyro_bias_deg_s)
    # A gyro sample is the rate over the interval that ends at its time, (t_{k-1}, t_k], as a
    # real gyro's averaged output is and as the replay takes it: the turn from the previous
    # sample's attitude to this one's.
    w_before = (0.0, 0.0, 0.0)
    out = []
    for k in range(int(seconds * rate_hz)):
        t = k * dt
        tt = t - rest_s
        w = ((math.radians(70) * math.sin(0.9 * tt), math.radians(55) * math.cos(0.6 * tt + 1.0), math.radians(40))
             if tt >= 0 else (0.0, 0.0, 0.0))
        accel = tuple(-c + rng.gauss(0.0, accel_noise_m_s2) if accel_noise_m_s2 else -c for c in rotate_t(q, (0.0, 0.0, G)))
        m = rotate_t(q, field)
        if soft_iron_body is not None:
            m = solve3(soft_iron_body, m)
        mag = tuple(m[i] + hard_iron_body_uT[i] + (rng.gauss(0.0, mag_noise_uT) if mag_noise_uT else 0.0) for i in range(3))
        gyro = tuple(w_before[i] + bias[i] + (rng.gauss(0.0, math.radians(gyro_noise_deg_s)) if gyro_noise_deg_s else 0.0)
                     for i in range(3))
        w_before = w
        out.append((t, gyro, accel, mag))
        # q <- q * exp(w dt / 2)
        n = math.sqrt(sum(c * c for c in w)) * dt
        s = math.sin(n / 2) / (n / dt) if n > 0 else 0.5 * dt
        q = qmul(q, (math.cos(n / 2), w[0] * s, w[1] * s, w[2] * s))
        norm = math.sqrt(sum(c * c for c in q))
        q = tuple(c / norm for c in q)
    return out


def solve3(A, v):
    a, b, c = A
    det = (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]))
    cols = []
    for i in range(3):
        M = [list(r) for r in A]
        for r in range(3):
            M[r][i] = v[r]
        cols.append((M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                     M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det)
    return tuple(cols)


def clamp16(x):
    return max(-32768, min(32767, int(round(x))))


def raw_counts(sample):
    """MotionCal's nine counts (accel 1/8192 g, gyro 1/16 deg/s, mag 0.1 uT) in sensor axes."""
    t, w, a, m = sample
    a_s, w_s, m_s = z_up(a), z_up(w), z_up(m)
    return ([clamp16(c / G * 8192) for c in a_s] + [clamp16(math.degrees(c) * 16) for c in w_s] +
            [clamp16(c * 10) for c in m_s])


def raw_line(sample):
    return "Raw:" + ",".join(map(str, raw_counts(sample))) + "\r\n"


def decoded(counts):
    """What the counts mean in FRD (MotionCal's scales, then the z-up axes to FRD)."""
    a = [c / 8192 * G for c in counts[0:3]]
    w = [math.radians(c / 16) for c in counts[3:6]]
    m = [c * 0.1 for c in counts[6:9]]
    return z_up(w), z_up(a), z_up(m)


def crc16_update(crc, byte):
    """The sketches' check (Adafruit_AHRS calibration.ino crc16_update, avr-libc _crc16_update)."""
    crc ^= byte
    for _ in range(8):
        crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
    return crc


def receive_calibration(packet):
    """The sketches' receiveCalibration(): 117, 84, CRC over all 68 bytes 0, then the floats.
    Returns (offsets[0..5], hard_iron[3], field, soft_iron 3x3 row by row)."""
    assert len(packet) == 68, len(packet)
    assert packet[0] == 117 and packet[1] == 84, packet[:2]
    crc = 0xFFFF
    for b in packet:
        crc = crc16_update(crc, b)
    assert crc == 0, "CRC-16 check failed: %04x" % crc
    f = struct.unpack("<16f", packet[2:66])
    soft = [f[10], f[13], f[14], f[13], f[11], f[15], f[14], f[15], f[12]]
    return list(f[0:6]), list(f[6:9]), f[9], soft


def cal_lines(offsets, hard_iron, field, soft):
    """The sketches' echo of what they store (3 decimals in Cal1:, 4 in Cal2:)."""
    cal1 = "Cal1:" + ",".join("%.3f" % v for v in list(offsets) + list(hard_iron)) + ",%.3f\r\n" % field
    cal2 = "Cal2:" + ",".join("%.4f" % v for v in soft) + "\r\n"
    return cal1 + cal2


# --- The live runs' board (tests/live/test_live_pty.py, web/tests/serial_test.mjs live) -----
# A board lying still for 3 s, then tumbling, with a known hard iron and soft iron, a gyro
# bias, and white noise on every sensor, its readings quantised as MotionCal's counts
# (0.1 uT per magnetometer count).
LIVE_HARD_IRON_BODY_UT = (25.0, -15.0, 35.0)
LIVE_SOFT_IRON_BODY = ((1.03, 0.02, -0.01), (0.02, 0.97, 0.015), (-0.01, 0.015, 1.01))
LIVE_REST_S = 3.0
# What a device profile honestly states about this board (the simulation's own numbers):
# the gyro's white noise and turn-on bias, the magnetometer's noise and its soft iron (the
# largest deviation of W from E, 3 %, never calibrated: raw counts), no hard-iron calibration.
LIVE_DEVICE_PROFILE = {
    "name": "simulated-board",
    "summary": "tests/live/simulate.py's board: a MotionCal sketch's Raw: counts of a simulated tumble",
    "source": "the simulation's own numbers: gyro white noise 0.05 deg/s and a 0.5 deg/s bias, magnetometer noise "
              "0.15 uT with 0.1 uT counts, soft iron within 3 % of E, hard iron not calibrated",
    "gyro": {"noise_deg_s": 0.05, "turn_on_bias_deg_s": 0.5, "bias_stability_deg_s": 0.005,
             "bias_walk_deg_s_sqrt_s": 0.0, "scale_factor": 0.0, "misalignment_rad": 0.0},
    "magnetometer": {"noise_uT": 0.15, "soft_iron": 0.03, "soft_iron_calibrated": False},
    "calibration": {"hard_iron_calibrated": False, "hard_iron_residual_uT": 0.0},
}


def live_board(seconds, seed=7, soft_iron=True):
    return tumble(seconds, hard_iron_body_uT=LIVE_HARD_IRON_BODY_UT,
                  soft_iron_body=LIVE_SOFT_IRON_BODY if soft_iron else None, seed=seed,
                  rest_s=LIVE_REST_S, gyro_bias_deg_s=(0.4, -0.3, 0.25), gyro_noise_deg_s=0.05, accel_noise_m_s2=0.02,
                  mag_noise_uT=0.15)


# Lines a board's stream may hold besides its samples, one of each skip reason the decoder
# names, and a text line (counted apart).
BROKEN_LINES = [
    (b"NXPMotionSense CalibrateSensors\r\n", "text"),
    (b"\x00\xfe\xff@@\x7f\r\n", "garbled"),
    (b"Raw:1,2,3\r\n", "field_count"),
    (b"Raw:0,0,8192,0,0,0,nan,0,0\r\n", "not_finite"),
    (b"Raw:0,0,40000,0,0,0,200,0,-400\r\n", "out_of_range"),
    (b"Raw:0,0,8192,0,0,0,2.5,0,-400\r\n", "unparsable"),
]


def live_stream(samples, mess=False, pause_at_s=5.5, pause_s=1.0):
    """The board's output as events: ("line", bytes, sample) every 10 ms; with mess, the broken
    lines above at 1.5 s, 5 s and 9 s, one sample line cut across two writes 30 ms apart
    (("cut", first, second, sample)), and at pause_at_s a pause (("pause", pause_s)) during
    which the board moves on without sending: its samples are lost."""
    events = []
    k = 0
    while k < len(samples):
        t = samples[k][0]
        if mess and any(abs(t - m) < 0.005 for m in (1.5, 5.0, 9.0)):
            events += [("bytes", line) for line, _ in BROKEN_LINES]
        if mess and abs(t - pause_at_s) < 0.005:
            events.append(("pause", pause_s))
            k += int(round(pause_s * 100))
            continue
        line = raw_line(samples[k]).encode()
        if mess and abs(t - 6.0) < 0.005:
            events.append(("cut", line[:13], line[13:], samples[k]))
        else:
            events.append(("line", line, samples[k]))
        k += 1
    return events


def messy_skipped():
    """The skip reasons' counts of live_stream(mess=True) (three times each broken line)."""
    counts = {}
    for _, reason in BROKEN_LINES:
        if reason != "text":
            counts[reason] = counts.get(reason, 0) + 3
    return counts


if __name__ == "__main__":
    # python3 simulate.py live-stream SECONDS OUT.json: the messy stream for the page's test,
    # as base64 bytes with the pause's byte offset, and the truth in body and sensor axes.
    import base64
    import json
    import sys
    if len(sys.argv) != 4 or sys.argv[1] != "live-stream":
        sys.exit("usage: simulate.py live-stream SECONDS OUT.json")
    data, pause_at, pause_s, lines, line_ends = bytearray(), None, 0.0, 0, []
    for e in live_stream(live_board(float(sys.argv[2])), mess=True):
        if e[0] == "pause":
            pause_at, pause_s = len(data), e[1]
        elif e[0] == "cut":
            data += e[1] + e[2]
            lines += 1
            line_ends.append(len(data))
        elif e[0] == "line":
            data += e[1]
            lines += 1
            line_ends.append(len(data))
        else:
            data += e[1]
    json.dump({"bytes": base64.b64encode(bytes(data)).decode(), "pause_at_byte": pause_at, "pause_ms": 1000 * pause_s,
               "sample_lines": lines, "sample_line_ends": line_ends, "skipped": messy_skipped(), "text_lines": 3,
               "hard_iron_body_uT": LIVE_HARD_IRON_BODY_UT, "hard_iron_sensor_uT": list(z_up(LIVE_HARD_IRON_BODY_UT))},
              open(sys.argv[3], "w"))
