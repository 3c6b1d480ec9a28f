"""Build lab workbooks from Python lists, for the tests of the reader, the reduction and the store.

Values are given in kPa (stresses), kg/m^3 (densities), deg and h; ``units`` writes other
header units and converts the values to them, so a workbook in Pa holds the same quantities.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import openpyxl

from silocheck.units import G_STANDARD

#: Factor from the builder's input unit (kPa, kg/m^3) to a header unit.
_FROM_KPA = {"Pa": 1e3, "kPa": 1.0, "MPa": 1e-3}
_FROM_KG_M3 = {"kg/m3": 1.0, "kg/m^3": 1.0, "kg/m³": 1.0, "t/m3": 1e-3, "g/cm3": 1e-3, "kN/m3": G_STANDARD / 1e3, "N/m3": G_STANDARD}


def write_lab_workbook(
    path: str | Path,
    material: dict[str, Any],
    loci: list[tuple] | None = None,
    walls: dict[str, list[tuple[float, float]]] | None = None,
    density: list[tuple[float, float]] | None = None,
    flow_function: list[tuple] | None = None,
    units: dict[str, str] | None = None,
    repeat_preshear: bool = True,
) -> Path:
    """Write a workbook and return its path.

    Parameters
    ----------
    material : dict
        ``Material`` rows, key as written in column A -> value (``{"name": "limestone",
        "bulk density [kg/m3]": 1200}``).
    loci : list of (test, sigma_E [kPa], tau_E [kPa], [(sigma, tau) [kPa], ...], storage_h)
        ``storage_h`` may be omitted or None (no storage time column when all are). None: no
        ``Yield loci`` sheet.
    walls : dict wall name -> [(sigma_w, tau_w) [kPa], ...], optional
    density : [(sigma_1 [kPa], rho_b [kg/m^3]), ...], optional
    flow_function : [(sigma_1, f_c [kPa], rho_b, delta, phi_lin, storage_h), ...], optional
        Trailing items may be left out; None items are left empty.
    units : dict, optional
        ``{"stress": "Pa", "density": "kN/m3"}``: header units (values converted to them).
    repeat_preshear : bool
        Write the preshear values on every row of a test (True) or on its first row only.
    """
    units = {"stress": "kPa", "density": "kg/m3", **(units or {})}
    s, d = units["stress"], units["density"]
    fs, fd = _FROM_KPA[s], _FROM_KG_M3[d]
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Material"
    for key, value in material.items():
        ws.append((key, value))
    if loci is not None:
        ws = wb.create_sheet("Yield loci")
        timed = any(len(locus) > 4 and locus[4] is not None for locus in loci)
        header = ["test", f"preshear normal stress [{s}]", f"preshear shear stress [{s}]", f"normal stress [{s}]", f"shear stress [{s}]"]
        ws.append(header + (["storage time [h]"] if timed else []))
        for locus in loci:
            test, sigma_e, tau_e, points = locus[:4]
            hours = locus[4] if len(locus) > 4 else None
            for i, (sigma, tau) in enumerate(points):
                first = repeat_preshear or i == 0
                row = [test, sigma_e * fs if first else None, tau_e * fs if first else None, sigma * fs, tau * fs]
                ws.append(row + ([hours if first else None] if timed else []))
    if walls is not None:
        ws = wb.create_sheet("Wall friction")
        ws.append(["wall", f"normal stress [{s}]", f"shear stress [{s}]"])
        for wall, points in walls.items():
            for sigma, tau in points:
                ws.append([wall, sigma * fs, tau * fs])
    if density is not None:
        ws = wb.create_sheet("Density")
        ws.append([f"major principal stress [{s}]", f"bulk density [{d}]"])
        for sigma_1, rho in density:
            ws.append([sigma_1 * fs, rho * fd])
    if flow_function is not None:
        ws = wb.create_sheet("Flow function")
        ws.append(
            [
                f"major principal stress [{s}]",
                f"unconfined yield strength [{s}]",
                f"bulk density [{d}]",
                "effective angle of internal friction [deg]",
                "angle of internal friction [deg]",
                "storage time [h]",
            ]
        )
        factors = (fs, fs, fd, 1.0, 1.0, 1.0)
        for row in flow_function:
            ws.append([None if v is None else v * f for v, f in zip(row, factors)])
    path = Path(path)
    wb.save(path)
    return path
