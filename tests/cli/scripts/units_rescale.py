#!/usr/bin/env python3
"""Makes the logs of the unit-slip catalogue rows (tests/cli/catalogue_units.cmake).

units_rescale.py IN OUT FACTOR FIRST LAST [RENAME_FROM RENAME_TO]
  Multiplies columns FIRST..LAST (0-based) of every data row of IN by FACTOR and writes
  OUT; comment lines ('#') and a header line (a first field that is not a number) are kept,
  the header with RENAME_FROM replaced by RENAME_TO. CSV (',') and whitespace-separated
  (imu_tk .mat) files are both handled; the separator is kept.
"""
import sys

src, dst, factor, first, last = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
rename = sys.argv[6:8] if len(sys.argv) >= 8 else None
out = []
with open(src) as f:
    for line in f:
        body = line.rstrip("\r\n")
        if not body.strip() or body.lstrip().startswith("#"):
            out.append(body)
            continue
        sep = "," if "," in body else None
        fields = body.split(sep)
        try:
            float(fields[0])
        except ValueError:
            out.append(body.replace(rename[0], rename[1]) if rename else body)
            continue
        for i in range(first, last + 1):
            fields[i] = repr(float(fields[i]) * factor)
        out.append(("," if sep else " ").join(fields))
with open(dst, "w") as f:
    f.write("\n".join(out) + "\n")
