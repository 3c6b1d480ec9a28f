"""Write examples/lab/coal_shear_tests.xlsx: a lab workbook of a cohesive coal, as a shear tester reports it.

The numbers are synthetic but shaped like real results: each consolidation level's shear
points lie within a few Pa of the yield locus tau = c + sigma tan(38 deg), with c rising with
the preshear stress; the 24 h time tests have a larger cohesion; the wall test on stainless
steel 2B has an adhesion of 0.15 kPa. Run it again to rebuild the file: the values are fixed,
but the bytes (and so the SHA-256) change with the save time, as for any re-saved workbook, so a
rebuilt file imports as a new version.

    python examples/lab/build_coal_workbook.py
"""

from __future__ import annotations

import datetime
import math
from pathlib import Path

import openpyxl

PHI = 38.0  # deg, the slope of every yield locus
SCATTER = (0.004, -0.006, 0.003)  # kPa, the shear points' deviation from the locus


def locus_rows(test: str, sigma_e: float, c: float, hours: float) -> list[list]:
    """One consolidation level: the preshear point E (5 % below the locus) and three shear points [kPa]."""
    t = math.tan(math.radians(PHI))
    tau_e = 0.95 * (c + sigma_e * t)
    return [
        [test, sigma_e, round(tau_e, 4), round(f * sigma_e, 4), round(c + f * sigma_e * t + d, 4), hours]
        for f, d in zip((0.25, 0.5, 0.75), SCATTER)
    ]


def build(path: Path) -> Path:
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Material"
    for row in (
        ("name", "Coal (lab)"),
        ("bulk density [kg/m3]", 900),
        ("source", "synthetic example of a ring shear test report (silocheck examples)"),
        ("lab", "example bulk solids laboratory"),
        ("test date", datetime.date(2026, 11, 30)),
        ("particle size [mm]", 3),
        ("moisture [%]", 8.5),
    ):
        ws.append(row)
    ws = wb.create_sheet("Yield loci")
    ws.append(
        [
            "test",
            "preshear normal stress [kPa]",
            "preshear shear stress [kPa]",
            "normal stress [kPa]",
            "shear stress [kPa]",
            "storage time [h]",
        ]
    )
    for test, sigma_e, c, hours in (
        ("L1", 1.0, 0.30, 0),
        ("L2", 2.5, 0.45, 0),
        ("L3", 6.0, 0.75, 0),
        ("T1", 1.0, 0.70, 24),
        ("T2", 2.5, 0.95, 24),
        ("T3", 6.0, 1.30, 24),
    ):
        for row in locus_rows(test, sigma_e, c, hours):
            ws.append(row)
    ws = wb.create_sheet("Wall friction")
    ws.append(["wall", "normal stress [kPa]", "shear stress [kPa]"])
    for sigma_w in (1.0, 2.0, 4.0, 8.0):
        ws.append(["stainless 2B", sigma_w, round(0.15 + sigma_w * math.tan(math.radians(22.0)), 4)])
    ws = wb.create_sheet("Density")
    ws.append(["major principal stress [kPa]", "bulk density [kg/m3]"])
    for sigma_1 in (2.0, 4.0, 8.0, 16.0):
        ws.append([sigma_1, round(880.0 * sigma_1**0.03, 1)])
    wb.save(path)
    return path


if __name__ == "__main__":
    print(build(Path(__file__).with_name("coal_shear_tests.xlsx")))
