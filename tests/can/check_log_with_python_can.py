#!/usr/bin/python3
"""Independent readers of our CAN output: python-can reads bus.log and bus.asc, canmatrix loads bus.dbc.

usage: check_log_with_python_can.py FIXTURE DIR
Runs FIXTURE DIR (wb_can_log_fixture), then checks that
 (a) can.CanutilsLogReader reads every frame of DIR/bus.log, and can.ASCReader every frame of
     DIR/bus.asc, with the timestamp (1e-6 s), arbitration id, is_extended_id and data of
     DIR/expected.csv, and
 (b) canmatrix, loading DIR/bus.dbc, decodes CCVS1's WheelBasedVehicleSpeed from those frames to
     the truth speed within its resolution, 1/256 km/h (the fixture has no sensor noise).
Prints every mismatch (up to 20) and exits 1 if there is one.
"""
import csv
import os
import subprocess
import sys

import can
import canmatrix
import canmatrix.formats

TIME_TOL_S = 1e-6
SPEED_TOL_KMH = 1.0 / 256.0
CCVS1_ID = 0x18FEF100


def check_frames(log, messages, expected, errors):
    """Every frame python-can read from `log` against expected.csv, mismatches appended to errors."""
    if len(messages) != len(expected):
        errors.append(f"python-can read {len(messages)} frames from {log}, expected {len(expected)}")
    for n, (msg, row) in enumerate(zip(messages, expected), start=1):
        want_id = int(row["id_hex"], 16)
        want_data = bytes.fromhex(row["data_hex"])
        where = f"{log} frame {n} (t = {row['t_s']})"
        if abs(msg.timestamp - float(row["t_s"])) > TIME_TOL_S:
            errors.append(f"{where}: timestamp {msg.timestamp!r}, expected {row['t_s']}")
        if msg.arbitration_id != want_id or not msg.is_extended_id:
            errors.append(f"{where}: id 0x{msg.arbitration_id:X} extended={msg.is_extended_id}, "
                          f"expected 0x{want_id:08X} extended=True")
        if bytes(msg.data) != want_data:
            errors.append(f"{where}: data {bytes(msg.data).hex().upper()}, expected {row['data_hex']}")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    fixture, out_dir = sys.argv[1], sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    subprocess.run([fixture, out_dir], check=True)

    with open(os.path.join(out_dir, "expected.csv"), newline="") as f:
        expected = list(csv.DictReader(f))
    errors = []
    messages = list(can.CanutilsLogReader(os.path.join(out_dir, "bus.log")))
    check_frames("bus.log", messages, expected, errors)
    asc_messages = list(can.ASCReader(os.path.join(out_dir, "bus.asc")))
    check_frames("bus.asc", asc_messages, expected, errors)

    db = canmatrix.formats.loadp_flat(os.path.join(out_dir, "bus.dbc"))
    ccvs1 = db.frame_by_id(canmatrix.ArbitrationId(CCVS1_ID, extended=True))
    if ccvs1 is None:
        errors.append("canmatrix found no frame with id 0x18FEF100 in bus.dbc")

    speed_checks = 0
    for n, (msg, row) in enumerate(zip(messages, expected), start=1):
        want_id = int(row["id_hex"], 16)
        where = f"frame {n} (t = {row['t_s']})"
        if want_id == CCVS1_ID and ccvs1 is not None:
            decoded = ccvs1.decode(bytes(msg.data))
            speed = float(decoded["WheelBasedVehicleSpeed"].phys_value)
            truth = float(row["wheel_speed_kmh"])
            speed_checks += 1
            if abs(speed - truth) > SPEED_TOL_KMH:
                errors.append(f"{where}: canmatrix decodes wheel speed {speed} km/h, truth {truth} km/h")
    if speed_checks == 0:
        errors.append("no CCVS1 frame was checked")

    if errors:
        print(f"FAIL: {len(errors)} mismatch(es) between our CAN output and python-can/canmatrix:")
        for e in errors[:20]:
            print("  " + e)
        return 1
    print(f"OK: python-can read {len(messages)} frames from each log; canmatrix decoded {speed_checks} CCVS1 speeds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
