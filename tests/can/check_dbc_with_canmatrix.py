#!/usr/bin/python3
"""canmatrix, an independent reader, decodes sample frames through our DBC files as CanDecoder does.

usage: check_dbc_with_canmatrix.py FIXTURE DIR
Runs FIXTURE DIR (wb_dbc_decode_fixture), which writes DIR/<catalog>.dbc and
DIR/<catalog>_decoded.csv (every message's sample frames, one row per signal: the kind of raw value
the fixture put in the field and CanDecoder's value in the DBC's unit, "nan" for not available or
error). For every row canmatrix, loading the DBC, decodes the frame, and
 - a raw value its VAL_ table names "NotAvailable" or "Error" must be a not-available or error
   field, and CanDecoder's value NaN;
 - a physical value outside the signal's [min|max] (J1939's reserved codes) must be a reserved
   field, and CanDecoder's value NaN;
 - any other must be a valid field, and CanDecoder's value canmatrix's physical value (1e-9).
Also checks canmatrix's own named_value on the state signals (factor 1, offset 0; canmatrix 0.9.5
compares VAL_ keys with the physical value, so on scaled signals it does not find them, and we
look the raw value up in the signal's table as the DBC format defines it).
Prints every mismatch (up to 20) and exits 1 if there is one.
"""
import csv
import math
import os
import subprocess
import sys

import canmatrix
import canmatrix.formats

CATALOGS = ("j1939_truck", "j1939_truck_gnss", "shuttle_ev")
REL_TOL = 1e-9
CODE_NAMES = {"NotAvailable": "not_available", "Error": "error"}


def check_catalog(out_dir, catalog, errors):
    db = canmatrix.formats.loadp_flat(os.path.join(out_dir, catalog + ".dbc"))
    with open(os.path.join(out_dir, catalog + "_decoded.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    counts = {"valid": 0, "not_available": 0, "error": 0, "reserved": 0}
    for n, row in enumerate(rows, start=2):
        where = f"{catalog}_decoded.csv:{n} {row['signal']} in {row['id_hex']}#{row['data_hex']}"
        frame = db.frame_by_id(canmatrix.ArbitrationId(int(row["id_hex"], 16), extended=row["extended"] == "1"))
        if frame is None:
            errors.append(f"{where}: canmatrix finds no frame with this id in {catalog}.dbc")
            continue
        decoded = frame.decode(bytes.fromhex(row["data_hex"]))
        if row["signal"] not in decoded:
            errors.append(f"{where}: canmatrix decodes no such signal")
            continue
        d = decoded[row["signal"]]
        signal = d.signal
        raw = int(d.raw_value)
        phys = float(d.phys_value)
        ours = float(row["value"])
        name = signal.values.get(raw)
        if name in CODE_NAMES:
            verdict = CODE_NAMES[name]
        elif phys < float(signal.min) - 1e-12 or phys > float(signal.max) + 1e-12:
            verdict = "reserved"
        else:
            verdict = "valid"
        counts[verdict] += 1
        if verdict != row["kind"]:
            errors.append(f"{where}: canmatrix reads raw {raw} (phys {phys}, {name}) as {verdict}, "
                          f"the field is {row['kind']}")
        elif verdict == "valid":
            if math.isnan(ours) or abs(ours - phys) > REL_TOL * max(1.0, abs(phys)):
                errors.append(f"{where}: canmatrix decodes {phys}, CanDecoder {ours}")
        elif not math.isnan(ours):
            errors.append(f"{where}: canmatrix says {verdict}, CanDecoder decodes {ours} instead of NaN")
        # canmatrix's own lookup where 0.9.5 can do it (it compares keys with the physical value).
        if signal.values and float(signal.factor) == 1.0 and float(signal.offset) == 0.0:
            named = d.named_value
            if raw in signal.values and named != signal.values[raw]:
                errors.append(f"{where}: canmatrix named_value {named!r}, expected {signal.values[raw]!r}")
    return counts


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    fixture, out_dir = sys.argv[1], sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    subprocess.run([fixture, out_dir], check=True)
    errors = []
    summary = []
    for catalog in CATALOGS:
        counts = check_catalog(out_dir, catalog, errors)
        summary.append(f"{catalog}: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
        if counts["valid"] == 0:
            errors.append(f"{catalog}: no valid sample checked")
    truck = dict(item.split(" ")[::-1] for item in summary[0].split(": ")[1].split(", "))
    for kind in ("not_available", "error", "reserved"):
        if int(truck[kind]) == 0:
            errors.append(f"j1939_truck: no {kind} sample checked")
    if errors:
        print(f"FAIL: {len(errors)} mismatch(es) between canmatrix and CanDecoder:")
        for e in errors[:20]:
            print("  " + e)
        return 1
    print("OK: canmatrix and CanDecoder agree; " + "; ".join(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
