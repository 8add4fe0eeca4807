#!/usr/bin/env python3
"""Writes the hand-made test exports of this folder, byte by byte (see README.md).

Run from this folder: python3 make_layouts.py. The outputs are committed; CI does not run this.
"""

src = open("hysitron_RobinSteel0000LC.txt", "rb").read()
lines = src.split(b"\n")
if lines[-1] == b"":
    lines.pop()
date, blank, count, header, records = lines[0], lines[1], lines[2], lines[3], lines[4:]
data = [r for r in records if r.strip()]  # 5304 records, segment separators dropped
three = [b"\t".join(r.split(b"\t")[:3]) for r in data]
head3 = b"Depth (nm)\tLoad (\xb5N)\tTime (s)"

# TriboScan 12 / TI 990: three columns, no segment separators, header lines CRLF, every data
# record ended by a bare CR, Latin-1 micro sign.
with open("triboscan12_steel_3col_cr.txt", "wb") as f:
    f.write(date + b"\r\n\r\n" + count + b"\r\n" + head3 + b"\r\n")
    f.write(b"".join(r + b"\r" for r in three))

# The same export re-saved as UTF-8 (micro sign as C2 B5) with LF line ends.
with open("triboscan12_steel_3col_utf8_lf.txt", "wb") as f:
    body = date + b"\n\n" + count + b"\n" + head3 + b"\n" + b"".join(r + b"\n" for r in three)
    f.write(body.replace(b"\xb5", b"\xc2\xb5"))

# The five-column real export with CRLF line ends (as Windows tools re-save it).
with open("hysitron_steel_5col_crlf.txt", "wb") as f:
    f.write(b"\r\n".join(lines) + b"\r\n")

# A TriboScan results export: an Oliver-Pharr table, not a curve (must be refused).
with open("triboscan_results_export.txt", "wb") as f:
    f.write(b"Number of Data Points = 3\r\n\r\n")
    f.write(b"File Name\thc(nm)\tPmax(\xb5N)\tS(\xb5N/nm)\tA(nm^2)\thmax(nm)\tEr(GPa)\tH(GPa)\r\n")
    f.write(b"RobinSteel0000LC.hys\t142.31\t2999.76\t212.4\t6.21e5\t161.0\t238.9\t4.83\r\n")
    f.write(b"RobinSteel0001LC.hys\t141.87\t2999.81\t210.9\t6.17e5\t160.4\t237.9\t4.86\r\n")
    f.write(b"RobinSteel0002LC.hys\t143.02\t2999.70\t213.2\t6.27e5\t161.7\t238.5\t4.78\r\n")


def analytic():
    """Flat-punch-like test with a known answer: approach from -20 nm with F = 0, loading
    F = 0.5 uN/nm * h to h = 100 nm, unloading F = 1.25 uN/nm * (h - 60 nm) down to 60 nm,
    then out of contact (F = 0) to 50 nm; 0.5 nm between records, 0.1 s apart.
    Contact 0, h_max 100 nm, F_max 50 uN, E_tot 2.5 pJ, E_el 1 pJ, E_pl 1.5 pJ."""
    rows = []
    h = [-20 + 0.5 * k for k in range(41)]
    h += [0.5 * k for k in range(1, 201)]
    h += [100 - 0.5 * k for k in range(1, 101)]
    for i, x in enumerate(h):
        unloading = i > 240
        f = (1.25 * (x - 60) if x > 60 else 0.0) if unloading else max(0.0, 0.5 * x)
        rows.append((x, f, 0.1 * i))
    return rows


rows = analytic()
# European spreadsheet export: ';' separated, decimal comma, mN, comments and a metadata line.
with open("flat_punch_semicolon_comma.csv", "wb") as f:
    f.write(b"# analytic flat-punch test (make_layouts.py)\r\n")
    f.write(b"Sample: analytic; operator: aggfit tests\r\n")
    f.write(b"Depth (nm);Load (mN);Time (s)\r\n")
    for x, F, t in rows:
        f.write(("%.4f;%.6f;%.2f\r\n" % (x, F / 1000, t)).replace(".", ",").encode())

# Plain CSV with bracketed units and no time column.
with open("flat_punch_brackets.csv", "wb") as f:
    f.write(b"h [nm],F [uN]\n")
    for x, F, t in rows:
        f.write(b"%.4f,%.4f\n" % (x, F))
