#!/usr/bin/python3
"""Independent readers of a `weighbridge run` directory (Debian's python3-can and python3-canmatrix):
python-can must read every line of bus.log, and the wheel speed decoded through bus.dbc by canmatrix
must match the wheel speed of truth.csv within the sensor noise and the J1939 resolution.

Usage: /usr/bin/python3 check_run_outputs.py RUN_DIR
"""
import bisect
import csv
import math
import sys
import tomllib

import can
import canmatrix.formats


def main(run_dir):
    frames = list(can.CanutilsLogReader(f"{run_dir}/bus.log"))
    with open(f"{run_dir}/bus.log") as f:
        lines = sum(1 for line in f if line.strip())
    if len(frames) != lines:
        return f"python-can read {len(frames)} frames of {lines} lines"
    if not all(m.is_extended_id for m in frames):
        return "a J1939 frame was read as a standard 11-bit frame"
    if any(b.timestamp < a.timestamp for a, b in zip(frames, frames[1:])):
        return "bus.log is not in time order"

    matrix = canmatrix.formats.loadp_flat(f"{run_dir}/bus.dbc")
    ccvs = next(f for f in matrix.frames if f.name == "CCVS1")
    speed_signal = next(s for s in ccvs.signals if "84" in (s.comment or "") or "Speed" in s.name)

    # CCVS1 carries the wheel-based speed: the wheels' angular speed times the radius the ECU was
    # calibrated with (the nominal one), so the tyre's slip is in it.
    with open(f"{run_dir}/scenario.resolved.toml", "rb") as f:
        radius_m = tomllib.load(f)["vehicle"]["wheels"]["radius_m"]
    with open(f"{run_dir}/truth.csv") as f:
        truth = [(float(r["t_s"]), float(r["wheel_speed_radps"]) * radius_m * 3.6) for r in csv.DictReader(f)]
    times = [t for t, _ in truth]

    ccvs_id = ccvs.arbitration_id.id
    errors = []
    for m in frames:
        if (m.arbitration_id & 0x03FFFF00) != (ccvs_id & 0x03FFFF00):
            continue
        decoded = ccvs.decode(bytes(m.data))
        speed_kmh = float(decoded[speed_signal.name].raw_value) * float(speed_signal.factor) + float(speed_signal.offset)
        i = bisect.bisect_left(times, m.timestamp)
        if i == 0 or i >= len(times):
            continue
        (t0, v0), (t1, v1) = truth[i - 1], truth[i]
        truth_kmh = v0 + (v1 - v0) * (m.timestamp - t0) / (t1 - t0)
        errors.append(speed_kmh - truth_kmh)
    if len(errors) < 100:
        return f"only {len(errors)} CCVS1 frames matched the truth"
    rms = math.sqrt(sum(e * e for e in errors) / len(errors))
    # Default wheel-speed noise is 0.02 m/s = 0.072 km/h; quantisation adds 1/256/sqrt(12) km/h and
    # interpolating a 0.1 s truth trace adds a little during hard acceleration: 0.1 km/h bounds it.
    if rms > 0.1:
        return f"decoded wheel speed differs from the truth by {rms:.3f} km/h RMS"
    print(f"python-can read {len(frames)} frames; canmatrix decoded {len(errors)} CCVS1 speeds, "
          f"RMS difference to truth {rms:.4f} km/h")
    return None


if __name__ == "__main__":
    problem = main(sys.argv[1])
    if problem:
        print("FAIL:", problem)
        sys.exit(1)
