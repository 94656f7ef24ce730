#!/usr/bin/python3
"""`weighbridge decode` end to end, with canmatrix as the independent reader of the same DBC.

usage: check_decode_with_canmatrix.py WEIGHBRIDGE DBC WORK_DIR
Writes a candump log of sample frames for DBC (the hand-written tests/fuzz/corpus/fuzz_dbc DBC:
Intel and Motorola, signed, multiplexed, float, double, value tables, an extended id) with one bad
line in it, runs `weighbridge decode LOG --dbc DBC -o OUT.csv` and requires:
 - exit 0, the bad line and the count of skipped lines on stderr, no staging file left;
 - one row per frame; in each row every signal canmatrix decodes from that frame shows canmatrix's
   physical value (1e-9), or the name the signal's VAL_ table gives its raw value;
 - `--signals` on stdout: the same cells for the columns it names.
Prints every mismatch (up to 20) and exits 1 if there is one.
"""
import csv
import io
import math
import os
import shutil
import struct
import subprocess
import sys

import canmatrix.formats

WB, DBC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
REL_TOL = 1e-9

# (id, extended, payload): every message, several multiplexor values, signs and byte orders.
FRAMES = [
    (0x064, False, bytes([0x40, 0x1F, 0xF6, 0xAB, 0xC0, 0xFF, 0x38, 0x00])),
    (0x18FEF1FE, True, bytes([0x01, 0x34, 0x12, 0x05, 0, 0, 0, 0])),
    (0x18FEF1FE, True, bytes([0x02, 0xFF, 0xFF, 0x07, 0, 0, 0, 0])),
    (0x064, False, bytes([0xFF, 0xFF, 0x7F, 0x12, 0x34, 0x80, 0x00, 0x00])),
    (0x200, False, struct.pack("<f", -0.15625)),
    (0x201, False, struct.pack("<d", 1234.5)),
    (0x18FEF1FE, True, bytes([0x01, 0xFF, 0xFF, 0x0F, 0, 0, 0, 0])),
]


def candump_line(t_s, can_id, extended, data):
    ident = f"{can_id:08X}" if extended else f"{can_id:03X}"
    return f"({t_s:.6f}) can0 {ident}#{data.hex().upper()}\n"


def expected_cells(db, can_id, extended, data):
    """Column name -> the cell canmatrix's decoding gives, for the signals the frame carries."""
    frame = db.frame_by_id(canmatrix.ArbitrationId(can_id, extended=extended))
    cells = {}
    for name, decoded in frame.decode(data).items():
        signal = decoded.signal
        column = f"{frame.name}.{name}" + (f" [{signal.unit}]" if signal.unit else "")
        choice = None if signal.is_float else signal.values.get(int(decoded.raw_value))
        cells[column] = choice if choice is not None else float(decoded.phys_value)
    return cells


def same(cell, expected):
    if isinstance(expected, str):
        return cell == expected
    try:
        return math.isclose(float(cell), expected, rel_tol=REL_TOL, abs_tol=1e-12)
    except ValueError:
        return False


def compare(rows, db, errors, columns=None):
    if len(rows) != len(FRAMES):
        errors.append(f"{len(rows)} rows for {len(FRAMES)} frames")
    for n, (row, (can_id, extended, data)) in enumerate(zip(rows, FRAMES)):
        for column, expected in expected_cells(db, can_id, extended, data).items():
            if columns is not None and column not in columns:
                continue
            if column not in row or not same(row[column], expected):
                errors.append(f"row {n + 1} ({can_id:X}#{data.hex()}): {column} is {row.get(column)!r}, canmatrix {expected!r}")


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    log = os.path.join(WORK, "sample.log")
    with open(log, "w") as f:
        for i, (can_id, extended, data) in enumerate(FRAMES):
            f.write(candump_line(0.1 * i, can_id, extended, data))
            if i == 2:
                f.write("this is not a candump line\n")
    db = canmatrix.formats.loadp_flat(DBC)
    errors = []

    out = os.path.join(WORK, "decoded.csv")
    proc = subprocess.run([WB, "decode", log, "--dbc", DBC, "-o", out], capture_output=True, text=True)
    if proc.returncode != 0:
        errors.append(f"decode -o: exit {proc.returncode}: {proc.stderr.strip()}")
    if "sample.log:4:" not in proc.stderr or "1 bad line skipped of 8" not in proc.stderr:
        errors.append(f"the bad line and the count are not on stderr: {proc.stderr.strip()!r}")
    if sorted(os.listdir(WORK)) != ["decoded.csv", "sample.log"]:
        errors.append(f"decode left {sorted(os.listdir(WORK))}")
    with open(out, newline="") as f:
        compare(list(csv.DictReader(f)), db, errors)

    chosen = ["Torque", "MUX.ValueB"]
    proc = subprocess.run([WB, "decode", log, "--dbc", DBC, "--signals", ",".join(chosen)], capture_output=True, text=True)
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    header = proc.stdout.splitlines()[0] if proc.stdout else ""
    if header != "t_s,ENGINE.Torque [Nm],MUX.ValueB [A]":
        errors.append(f"--signals header is {header!r}")
    # A row is written per frame that carries a chosen signal: ENGINE's two, and MUX with mode 2.
    carried = [i for i, (can_id, _, data) in enumerate(FRAMES) if can_id == 0x064 or (can_id == 0x18FEF1FE and data[0] == 2)]
    if len(rows) != len(carried):
        errors.append(f"--signals: {len(rows)} rows, expected {len(carried)}")
    for row, i in zip(rows, carried):
        can_id, extended, data = FRAMES[i]
        for column, expected in expected_cells(db, can_id, extended, data).items():
            if column in row and not same(row[column], expected):
                errors.append(f"--signals row of frame {i + 1}: {column} is {row[column]!r}, canmatrix {expected!r}")

    for e in errors[:20]:
        print("FAIL:", e)
    print(f"decode checked against canmatrix: {len(FRAMES)} frames, {len(errors)} mismatches")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
