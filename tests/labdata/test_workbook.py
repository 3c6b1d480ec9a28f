"""The lab workbook reader: layout, units, synonyms, and one-sentence errors that name the sheet and the cell.

Regression tests of the reader against workbooks built here (no published values involved):
each bad input checks that the message names the sheet, the cell and what was expected.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import re
import zipfile
from pathlib import Path

import openpyxl
import pytest

from silocheck.errors import SilocheckError
from silocheck.labdata.model import CellRef
from silocheck.labdata.workbook import SHEETS, UNIT_SPELLINGS, UNITS, WorkbookError, read_workbook, split_header, write_template
from silocheck.units import G_STANDARD
from tests.labdata.workbooks import write_lab_workbook

MATERIAL = {"name": "limestone powder", "bulk density [kg/m3]": 1200}
LOCI = [
    ("A", 5.0, 3.2, [(1.0, 1.3), (2.0, 1.9), (3.5, 2.6)], 0),
    ("B", 10.0, 6.1, [(2.0, 2.2), (5.0, 4.0), (7.0, 5.1)], 0),
]


def _write(tmp_path, name="lab.xlsx", **kw):
    kw.setdefault("material", MATERIAL)
    kw.setdefault("loci", LOCI)
    return write_lab_workbook(tmp_path / name, **kw)


def _edit(path, sheet, **cells):
    """Set cells (``D3=value``) of one sheet and save."""
    wb = openpyxl.load_workbook(path)
    for coord, value in cells.items():
        wb[sheet][coord] = value
    wb.save(path)
    return path


def _error(path) -> str:
    with pytest.raises(WorkbookError) as info:
        read_workbook(path)
    message = str(info.value)
    assert message.replace("e.g. ", "").count(". ") == 0 and "\n" not in message, f"not one sentence: {message}"
    return message


# ------------------------------------------------------------------------------ good input


def test_reads_loci_walls_density_and_flow_function_in_si(tmp_path):
    path = _write(
        tmp_path,
        material={
            **MATERIAL,
            "source": "lab report 17",
            "lab": "Powder Lab",
            "test date": dt.datetime(2024, 3, 1),
            "particle size [mm]": 0.05,
            "moisture [%]": 1.5,
            "operator": "J. Doe",
        },
        walls={"stainless 2B": [(2.0, 0.8), (5.0, 1.9), (10.0, 3.7)], "mild steel": [(5.0, 2.5), (10.0, 4.9)]},
        density=[(1.0, 1100.0), (10.0, 1250.0)],
        flow_function=[(9.5, 2.8, 1200.0, 42.0, 33.0, 0), (18.0, 4.5, None, None, None, 24)],
    )
    wb = read_workbook(path)
    assert wb.name == "limestone powder"
    assert wb.properties == {
        "name": "limestone powder",
        "bulk_density": 1200.0,
        "source": "lab report 17",
        "lab": "Powder Lab",
        "test_date": "2024-03-01",
        "particle_size": pytest.approx(5e-5),
        "moisture": 1.5,
        "operator": "J. Doe",
    }
    assert wb.file_name == "lab.xlsx" and wb.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    a, b = wb.loci
    assert (a.test, a.preshear.sigma, a.preshear.tau, a.storage_time_h) == ("A", 5000.0, 3200.0, 0.0)
    assert [(p.sigma, p.tau) for p in a.points] == [(1000.0, 1300.0), (2000.0, 1900.0), (3500.0, 2600.0)]
    assert a.points[0].ref == CellRef("Yield loci", 2) and b.points[-1].ref == CellRef("Yield loci", 7)
    assert b.preshear.ref == CellRef("Yield loci", 5)
    assert [w.wall for w in wb.walls] == ["stainless 2B", "mild steel"]
    assert [(p.sigma, p.tau) for p in wb.walls[1].points] == [(5000.0, 2500.0), (10000.0, 4900.0)]
    assert [(d.sigma_1, d.bulk_density) for d in wb.density] == [(1000.0, 1100.0), (10000.0, 1250.0)]
    ff0, ff1 = wb.flow_function
    assert (ff0.sigma_1, ff0.f_c, ff0.bulk_density, ff0.delta, ff0.phi_lin, ff0.storage_time_h) == (9500.0, 2800.0, 1200.0, 42.0, 33.0, 0.0)
    assert (ff1.bulk_density, ff1.delta, ff1.phi_lin, ff1.storage_time_h) == (None, None, None, 24.0)


def test_preshear_given_on_the_first_row_only_is_the_same_as_repeated(tmp_path):
    repeated = read_workbook(_write(tmp_path, "r.xlsx"))
    first_only = read_workbook(_write(tmp_path, "f.xlsx", repeat_preshear=False))
    assert first_only.loci == repeated.loci


def test_storage_time_of_a_time_consolidation_test(tmp_path):
    wb = read_workbook(
        _write(
            tmp_path,
            loci=[("A", 5.0, 3.2, [(1.0, 1.3), (2.0, 1.9)], 0), ("A24", 5.0, 3.2, [(1.0, 1.6), (2.0, 2.2)], 24)],
            repeat_preshear=False,
        )
    )
    assert [(locus.test, locus.storage_time_h) for locus in wb.loci] == [("A", 0.0), ("A24", 24.0)]


def test_rows_of_one_test_need_not_be_contiguous_and_numeric_test_names_read_as_text(tmp_path):
    path = _write(tmp_path, loci=[(1, 5.0, 3.2, [(1.0, 1.3)]), (2, 10.0, 6.0, [(2.0, 2.2)]), (1, 5.0, 3.2, [(2.0, 1.9)])])
    wb = read_workbook(path)
    assert [(locus.test, len(locus.points)) for locus in wb.loci] == [("1", 2), ("2", 1)]


def test_a_locus_with_one_shear_point_is_read_the_reduction_judges_it(tmp_path):
    wb = read_workbook(_write(tmp_path, loci=[("A", 5.0, 3.2, [(1.0, 1.3)])]))
    assert len(wb.loci[0].points) == 1


def test_flow_function_alone_is_enough(tmp_path):
    wb = read_workbook(_write(tmp_path, loci=None, flow_function=[(9.5, 2.8)]))
    assert wb.loci == () and wb.flow_function[0].f_c == 2800.0


def test_trailing_and_inner_fully_empty_rows_are_skipped(tmp_path):
    path = _write(tmp_path)
    wb = openpyxl.load_workbook(path)
    ws = wb["Yield loci"]
    ws.insert_rows(4, amount=2)  # an empty block inside the data
    for row in range(20, 30):  # formatted but empty cells below the data
        ws.cell(row=row, column=2).number_format = "0.00"
    ws["H1"], ws["H3"] = "notes", "checked"  # a column the reader does not read
    wb.save(path)
    loci = read_workbook(path).loci
    assert [len(locus.points) for locus in loci] == [3, 3]
    assert loci[0].points[2].ref.row == 6


@pytest.mark.parametrize("unit", ["Pa", "MPa"])
def test_pa_and_mpa_headers_give_the_same_si_values_as_kpa(tmp_path, unit):
    ref = read_workbook(_write(tmp_path, "kpa.xlsx", walls={"w": [(2.0, 0.8)]}, density=[(5.0, 900.0)], flow_function=[(9.5, 2.8)]))
    other = read_workbook(
        _write(
            tmp_path, "other.xlsx", walls={"w": [(2.0, 0.8)]}, density=[(5.0, 900.0)], flow_function=[(9.5, 2.8)], units={"stress": unit}
        )
    )
    for x, y in zip(ref.loci + ref.walls, other.loci + other.walls, strict=True):
        assert [v for p in x.points for v in (p.sigma, p.tau)] == pytest.approx([v for p in y.points for v in (p.sigma, p.tau)], rel=1e-12)
    assert other.loci[0].preshear.sigma == pytest.approx(5000.0, rel=1e-12)
    assert other.density[0].sigma_1 == pytest.approx(5000.0, rel=1e-12) and other.flow_function[0].f_c == pytest.approx(2800.0, rel=1e-12)


@pytest.mark.parametrize("unit", ["kN/m3", "N/m3", "t/m3", "kg/m^3", "kg/m³"])
def test_weight_and_mass_density_units_give_the_bulk_density(tmp_path, unit):
    wb = read_workbook(_write(tmp_path, density=[(5.0, 850.0)], units={"density": unit}))
    assert wb.density[0].bulk_density == pytest.approx(850.0, rel=1e-12)


def test_kn_m3_is_divided_by_standard_gravity(tmp_path):
    path = _write(tmp_path, density=[(5.0, 850.0)])
    _edit(path, "Density", B1="bulk density [kN/m3]", B2=8.0)
    assert read_workbook(path).density[0].bulk_density == pytest.approx(8000.0 / G_STANDARD, rel=1e-12)


def test_material_units_in_column_c_and_other_length_and_time_units(tmp_path):
    path = _write(
        tmp_path,
        material={"Material name": "fly ash", "Bulk density": 0.9, "particle size": 20, "Date": "12.03.2024"},
        loci=[("A", 5.0, 3.2, [(1.0, 1.3)], 1)],
    )
    _edit(path, "Material", C2="t/m3", C3="µm")
    _edit(path, "Yield loci", F1="storage time (d)")
    wb = read_workbook(path)
    assert wb.properties == {
        "name": "fly ash",
        "bulk_density": pytest.approx(900.0),
        "particle_size": pytest.approx(2e-5),
        "test_date": "2024-03-12",
    }
    assert wb.loci[0].storage_time_h == 24.0


@pytest.mark.parametrize(
    "headers",
    [
        ("Test", "Preshear Normal Stress (kPa)", "preshear_shear_stress [kPa]", "  Normal   stress [kPa] ", "SHEAR STRESS [kPa]"),
        ("test id", "preshear sigma [kPa]", "tau_E [kPa]", "sigma [kPa]", "tau [kPa]"),
        ("locus", "consolidation stress [kPa]", "τe [kPa]", "σ [kPa]", "τ [kPa]"),
        ("test", "σE [kPa]", "preshear tau [kPa]", "normal load stress [kPa]", "τ (kPa)"),
    ],
    ids=["case-and-spacing", "ascii-synonyms", "greek", "mixed"],
)
def test_yield_loci_header_synonyms_case_and_spacing(tmp_path, headers):
    ref = read_workbook(_write(tmp_path, "ref.xlsx")).loci
    path = _write(tmp_path)
    _edit(path, "Yield loci", **{f"{c}1": h for c, h in zip("ABCDE", headers, strict=True)})
    assert read_workbook(path).loci == ref


def test_flow_function_density_and_wall_synonyms(tmp_path):
    path = _write(
        tmp_path, loci=None, walls={"w": [(2.0, 0.8)]}, density=[(5.0, 900.0)], flow_function=[(9.5, 2.8, 1000.0, 42.0, 33.0, 12.0)]
    )
    _edit(path, "Flow function", A1="sigma_1 [kPa]", B1="f_c [kPa]", C1="rho_b [kg/m3]", D1="δ [deg]", E1="phi_lin [°]", F1="time [h]")
    _edit(path, "Density", A1="σ1 [kPa]", B1="ρb [kg/m3]")
    _edit(path, "Wall friction", A1="Wall material", B1="wall normal stress [kPa]", C1="wall shear stress [kPa]")
    wb = read_workbook(path)
    ff = wb.flow_function[0]
    assert (ff.sigma_1, ff.f_c, ff.bulk_density, ff.delta, ff.phi_lin, ff.storage_time_h) == (9500.0, 2800.0, 1000.0, 42.0, 33.0, 12.0)
    assert (wb.density[0].sigma_1, wb.density[0].bulk_density) == (5000.0, 900.0)
    assert wb.walls[0].points[0].sigma == 2000.0


def test_sheet_names_tolerate_case_and_underscores(tmp_path):
    path = _write(tmp_path)
    wb = openpyxl.load_workbook(path)
    wb["Yield loci"].title = "yield_loci"
    wb.save(path)
    loci = read_workbook(path).loci
    assert loci[0].points[0].ref == CellRef("yield_loci", 2)


def test_decimal_comma_text_is_accepted(tmp_path):
    path = _write(tmp_path)
    _edit(path, "Yield loci", D2="1,25", E2=" 1,5 ", B2="5,0")
    point = read_workbook(path).loci[0].points[0]
    assert (point.sigma, point.tau) == pytest.approx((1250.0, 1500.0), rel=1e-12)


def test_cached_formula_values_are_read(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", D2="=0.5*2")
    # give the formula a saved value, as Excel does when it saves (openpyxl writes none)
    with zipfile.ZipFile(path) as z:
        files = {n: z.read(n) for n in z.namelist()}
    name = next(n for n in files if n.startswith("xl/worksheets/") and b"<f>0.5*2</f>" in files[n])
    files[name] = files[name].replace(b"<f>0.5*2</f><v />", b"<f>0.5*2</f><v>1</v>")
    assert b"<v>1</v>" in files[name]
    with zipfile.ZipFile(path, "w") as z:
        for n, data in files.items():
            z.writestr(n, data)
    assert read_workbook(path).loci[0].points[0].sigma == 1000.0


def test_unknown_keys_of_the_material_sheet_are_kept_as_text(tmp_path):
    wb = read_workbook(_write(tmp_path, material={"name": "sand", "sample no": 17.0, "shear cell [type]": "RST-XS"}))
    assert wb.properties == {"name": "sand", "sample no": "17", "shear cell": "RST-XS type"}


# ------------------------------------------------------------------------------ bad input


def test_non_numeric_cell_names_sheet_cell_text_and_unit(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", D3="n/a")
    assert _error(path) == "sheet 'Yield loci', cell D3 holds the text 'n/a': expected a number in kPa"


def test_non_numeric_cell_names_the_header_unit(tmp_path):
    path = _edit(_write(tmp_path, units={"stress": "Pa"}), "Yield loci", E4="high")
    assert _error(path) == "sheet 'Yield loci', cell E4 holds the text 'high': expected a number in Pa"


def test_excel_error_value_is_named(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", D3="#DIV/0!")
    assert "sheet 'Yield loci', cell D3 holds the error value #DIV/0!: expected a number in kPa" == _error(path)


def test_partly_empty_row_names_the_first_empty_cell(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", D3=None, E3=None)
    message = _error(path)
    assert message.startswith(
        "sheet 'Yield loci', cell D3 is empty, but the row holds other values: expected a number in kPa for 'normal stress'"
    )


def test_empty_test_name_in_a_data_row(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", A4=None)
    assert _error(path).startswith("sheet 'Yield loci', cell A4 is empty, but the row holds other values: expected a text for 'test'")


def test_first_row_of_a_test_needs_the_preshear_values(tmp_path):
    path = _edit(_write(tmp_path, repeat_preshear=False), "Yield loci", C5=None)
    message = _error(path)
    assert message.startswith(
        "sheet 'Yield loci', cell C5 is empty, but it is the first row of test 'B': expected a number in kPa for 'preshear shear stress'"
    )


def test_preshear_that_differs_within_a_test_names_the_cell(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", B3=5.5)
    message = _error(path)
    assert message.startswith(
        "sheet 'Yield loci', cell B3: 'preshear normal stress' = 5.5 kPa differs from the value on the first row of test 'A' (row 2: 5 kPa)"
    )
    assert "expected the same value on every row of a test" in message


def test_formula_without_cached_value(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", D7="=B7/2")
    assert _error(path) == (
        "sheet 'Yield loci', cell D7 holds a formula with no saved value: open and save the workbook in Excel/LibreOffice so the values are stored"
    )


def test_formula_without_cached_value_in_the_material_sheet(tmp_path):
    path = _edit(_write(tmp_path), "Material", B2="=1000*1.2")
    assert _error(path).startswith("sheet 'Material', cell B2 holds a formula with no saved value")


@pytest.mark.parametrize(
    "sheets, fragment",
    [
        (["Yield loci"], "has no sheet 'Material': found the sheets 'Yield loci', expected 'Material' and 'Yield loci' or 'Flow function'"),
        (
            ["Material", "Wall friction"],
            "has neither a sheet 'Yield loci' nor a sheet 'Flow function': found the sheets 'Material', 'Wall friction', expected",
        ),
    ],
)
def test_missing_required_sheet_lists_found_and_expected(tmp_path, sheets, fragment):
    path = _write(tmp_path, walls={"w": [(1.0, 0.5)]})
    wb = openpyxl.load_workbook(path)
    for ws in list(wb.worksheets):
        if ws.title not in sheets:
            wb.remove(ws)
    wb.save(path)
    message = _error(path)
    assert message.startswith("workbook 'lab.xlsx' ") and fragment in message


def test_missing_column_lists_found_and_expected(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", E1="friction [kPa]")
    message = _error(path)
    assert message.startswith(
        "sheet 'Yield loci', row 1: the column 'shear stress' is missing: found 'test', 'preshear normal stress [kPa]'"
    )
    assert (
        "'friction [kPa]'" in message and "expected 'test', 'preshear normal stress'" in message and "'storage time' (optional)" in message
    )


def test_unknown_unit_names_the_unit_and_the_known_units(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", D1="normal stress [psi]")
    assert (
        _error(path)
        == "sheet 'Yield loci', cell D1: header 'normal stress [psi]' has the unit 'psi', which is not known for a stress: expected one of Pa, kPa, MPa"
    )


def test_unknown_density_unit(tmp_path):
    path = _edit(_write(tmp_path, density=[(5.0, 850.0)]), "Density", B1="bulk density [lb/ft3]")
    assert _error(path) == (
        "sheet 'Density', cell B1: header 'bulk density [lb/ft3]' has the unit 'lb/ft3', which is not known for a density: expected one of kg/m3, t/m3, g/cm3, kN/m3, N/m3"
    )


def test_header_without_unit_says_which_units_are_accepted(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", B1="preshear normal stress")
    assert _error(path) == (
        "sheet 'Yield loci', cell B1: header 'preshear normal stress' has no unit: expected the unit in brackets, e.g. 'preshear normal stress [kPa]' (accepted units: Pa, kPa, MPa)"
    )


def test_material_value_without_unit(tmp_path):
    path = _write(tmp_path, material={"name": "x", "bulk density": 1200})
    assert _error(path).startswith(
        "sheet 'Material', cell A2: the property 'bulk density' has no unit: expected it in brackets, e.g. 'bulk density [kg/m3]', or in column C"
    )


@pytest.mark.parametrize(
    "cell, value, fragment",
    [
        ("D3", -1.0, "sheet 'Yield loci', cell D3: normal stress = -1 kPa is out of range: expected a value >= 0 kPa"),
        ("E2", -0.2, "sheet 'Yield loci', cell E2: shear stress = -0.2 kPa is out of range: expected a value >= 0 kPa"),
        ("B2", 0.0, "sheet 'Yield loci', cell B2: preshear normal stress = 0 kPa is out of range: expected a value > 0 kPa"),
    ],
)
def test_negative_stress_names_the_cell_and_the_range(tmp_path, cell, value, fragment):
    path = _edit(_write(tmp_path), "Yield loci", **{cell: value})
    assert _error(path) == fragment


def test_negative_density(tmp_path):
    path = _edit(_write(tmp_path, density=[(5.0, 850.0)]), "Density", B2=-850)
    assert _error(path) == "sheet 'Density', cell B2: bulk density = -850 kg/m3 is out of range: expected a value > 0 kg/m3"


def test_negative_material_bulk_density(tmp_path):
    path = _write(tmp_path, material={"name": "x", "bulk density [kg/m3]": -5})
    assert _error(path) == "sheet 'Material', cell B2: bulk density = -5 kg/m3 is out of range: expected a value > 0 kg/m3"


def test_merged_header_cells(tmp_path):
    path = _write(tmp_path)
    wb = openpyxl.load_workbook(path)
    wb["Yield loci"].merge_cells("B1:C1")
    wb.save(path)
    assert _error(path) == "sheet 'Yield loci': the header cells B1:C1 are merged: expected one header per column (unmerge them)"


def test_duplicate_column(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", G1="sigma [kPa]")
    assert _error(path).startswith(
        "sheet 'Yield loci', cell G1: header 'sigma [kPa]' names the column 'normal stress' a second time (first in cell D1)"
    )


def test_material_without_name(tmp_path):
    path = _write(tmp_path, material={"bulk density [kg/m3]": 1200})
    assert _error(path).startswith("sheet 'Material' has no row 'name': expected a row with 'name' in column A")


def test_bad_test_date(tmp_path):
    path = _write(tmp_path, material={"name": "x", "test date": "March"})
    assert _error(path) == "sheet 'Material', cell B2 holds 'March': expected a date cell or a date as text YYYY-MM-DD"


@pytest.mark.parametrize(
    "name, message",
    [
        (
            "results.xlsx",
            "file 'results.xlsx' is not an Excel workbook (.xlsx) that can be read (BadZipFile): expected an .xlsx file saved by Excel or LibreOffice",
        ),
        ("results.csv", "file 'results.csv' is not an Excel workbook: expected an .xlsx file"),
        (
            "results.xls",
            "file 'results.xls' is an Excel 97-2003 workbook (.xls), which cannot be read: save it as an Excel workbook (.xlsx) in Excel/LibreOffice",
        ),
    ],
)
def test_not_an_xlsx_file_names_the_file(tmp_path, name, message):
    path = tmp_path / name
    path.write_text("sigma;tau\n1;2\n")
    assert _error(path) == message


def test_missing_file(tmp_path):
    assert "cannot be read" in _error(tmp_path / "nope.xlsx")


def test_workbook_error_is_a_silocheck_error():
    assert issubclass(WorkbookError, SilocheckError)


# ------------------------------------------------------------------------------ the template


def test_empty_template_gives_a_clear_error(tmp_path):
    path = write_template(tmp_path / "template.xlsx")
    assert _error(path) == "sheet 'Material', cell B2 is empty: expected the material's name"
    _edit(path, "Material", B2="wheat")
    assert _error(path) == (
        "workbook 'template.xlsx' has no test data: sheet 'Yield loci' and sheet 'Flow function' hold no rows below the header, "
        "expected at least one shear point or one flow function row"
    )


def test_template_round_trip(tmp_path):
    path = write_template(tmp_path / "template.xlsx")
    wb = openpyxl.load_workbook(path)
    assert wb.sheetnames == ["Instructions", "Material", *SHEETS]
    mat = wb["Material"]
    keys = {mat.cell(row=r, column=1).value: r for r in range(2, mat.max_row + 1)}
    mat.cell(row=keys["name"], column=2, value="wheat")
    mat.cell(row=keys["bulk density [kg/m3]"], column=2, value=780)
    mat.cell(row=keys["test date"], column=2, value=dt.date(2025, 6, 30))
    mat.cell(row=keys["particle size [mm]"], column=2, value=4)
    for row in [("A", 5, 2.9, 1, 1.0), ("A", 5, 2.9, 3, 2.1), ("A", 5, 2.9, 4, 2.7)]:
        wb["Yield loci"].append(row)
    wb["Wall friction"].append(("steel", 5, 1.9))
    wb["Density"].append((5, 800))
    wb["Flow function"].append((9, 0.4, 800, 28, 25, 0))
    wb.save(path)
    lab = read_workbook(path)
    assert lab.name == "wheat"
    assert lab.properties == {"name": "wheat", "bulk_density": 780.0, "test_date": "2025-06-30", "particle_size": pytest.approx(0.004)}
    assert [(p.sigma, p.tau) for p in lab.loci[0].points] == [(1000.0, 1000.0), (3000.0, 2100.0), (4000.0, 2700.0)]
    assert lab.loci[0].storage_time_h == 0.0
    assert lab.walls[0].points[0].tau == 1900.0 and lab.density[0].bulk_density == 800.0 and lab.flow_function[0].delta == 28.0


def test_template_headers_are_the_canonical_headers_with_their_units(tmp_path):
    wb = openpyxl.load_workbook(write_template(tmp_path / "t.xlsx"))
    for name, columns in SHEETS.items():
        headers = [c.value for c in wb[name][1]]
        assert headers == [f"{c.header} [{c.template_unit}]" if c.template_unit else c.header for c in columns]
        assert all(wb[name].cell(row=1, column=i + 1).comment for i in range(len(columns)))


# ------------------------------------------------------------------------------ the doc


DOC = (Path(__file__).resolve().parents[2] / "docs" / "excel-format.md").read_text()


def test_doc_example_runs_as_printed(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = re.findall(r"```python\n(.*?)```", DOC, flags=re.S)[-1]
    exec(compile(code, "docs/excel-format.md", "exec"), {})
    assert (tmp_path / "limestone.xlsx").exists()


def test_doc_lists_every_column_and_unit():
    for columns in SHEETS.values():
        for c in columns:
            assert f"| `{c.header}`" in DOC, c.header
    for units in UNITS.values():
        for unit in units:
            assert f"`{unit}`" in DOC, unit


# ------------------------------------------------------------------------------ tables


def test_every_template_unit_and_spelling_is_a_known_unit():
    for columns in SHEETS.values():
        for c in columns:
            assert c.kind == "text" or c.template_unit in UNITS[c.kind], c
    known = {u for units in UNITS.values() for u in units}
    assert set(UNIT_SPELLINGS.values()) <= known


def test_synonyms_are_unambiguous_within_a_sheet():
    from silocheck.labdata.workbook import _norm

    for name, columns in SHEETS.items():
        owner: dict[str, str] = {}
        for c in columns:
            for s in (c.key, c.header, *c.synonyms):
                assert owner.setdefault(_norm(s), c.key) == c.key, f"{name}: {s!r} names {owner[_norm(s)]} and {c.key}"


@pytest.mark.parametrize(
    "text, split", [("sigma (kPa)", ("sigma", "kPa")), ("σ1[kPa]", ("σ1", "kPa")), ("test", ("test", None)), ("τ [ Pa ]", ("τ", "Pa"))]
)
def test_split_header(text, split):
    assert split_header(text) == split


# ------------------------------------------------------------------------------ found in review


def test_a_misspelt_header_with_a_unit_is_an_error_not_a_dropped_column(tmp_path):
    """'storage tme [h]' dropped silently would turn 24 h tests into instantaneous ones."""
    loci = [(name, s, t, pts, 24) for name, s, t, pts, _ in LOCI]
    path = _edit(_write(tmp_path, loci=loci), "Yield loci", F1="storage tme [h]")
    message = _error(path)
    assert message.startswith("sheet 'Yield loci', cell F1: header 'storage tme [h]' is not a column of sheet 'Yield loci'")
    assert "did you mean 'storage time'?" in message


def test_a_header_without_a_unit_is_a_notes_column_and_is_not_read(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", F1="remarks", F2="operator: J. Smith")
    assert [lt.test for lt in read_workbook(path).loci] == ["A", "B"]


def test_two_sheets_that_read_as_one_are_an_error(tmp_path):
    path = _write(tmp_path)
    wb = openpyxl.load_workbook(path)
    wb.create_sheet("Yield_Loci")
    wb.save(path)
    assert _error(path) == (
        "workbook 'lab.xlsx' has two sheets 'Yield loci' and 'Yield_Loci' that both read as the same sheet: "
        "expected one of them (merge the rows, or rename the other sheet)"
    )


def test_a_thousands_separator_is_refused_as_ambiguous(tmp_path):
    path = _edit(_write(tmp_path, units={"stress": "Pa"}), "Yield loci", D2="1,250")
    message = _error(path)
    assert message.startswith("sheet 'Yield loci', cell D2 holds the text '1,250', which could be 1.250 (decimal comma) or 1250")
    assert "expected a number in Pa" in message


def test_an_excel_error_value_is_refused_in_a_text_column(tmp_path):
    path = _edit(_write(tmp_path), "Yield loci", A2="#N/A")
    assert _error(path) == "sheet 'Yield loci', cell A2 holds the error value #N/A: expected a text for 'test'"


def test_a_percentage_formatted_moisture_is_read_in_percent(tmp_path):
    path = _write(tmp_path, material={**MATERIAL, "moisture [%]": 0.085})
    wb = openpyxl.load_workbook(path)
    wb["Material"]["B3"].number_format = "0.0%"
    wb.save(path)
    assert read_workbook(path).properties["moisture"] == pytest.approx(8.5, rel=1e-12)


def test_a_formula_whose_saved_value_is_empty_text_is_an_empty_cell(tmp_path):
    """Excel saves =IF(Z8="","",Z8) of an empty Z8 as t="str" with an empty <v>: an empty cell, not a missing value."""
    path = _write(tmp_path)
    wb = openpyxl.load_workbook(path)
    for col in "ABCDE":
        wb["Yield loci"][f"{col}8"] = '=IF(Z8="","",Z8)'
    wb.save(path)
    with zipfile.ZipFile(path) as z:  # give the formulas the cached empty text Excel would have saved
        parts = {n: z.read(n) for n in z.namelist()}
    sheet = next(n for n in parts if n.startswith("xl/worksheets/") and b"IF(Z8" in parts[n])
    xml = parts[sheet].decode()
    xml = re.sub(r'<c r="([A-E]8)"([^>]*)><f>', r'<c r="\1"\2 t="str"><f>', xml)
    parts[sheet] = xml.encode()
    with zipfile.ZipFile(path, "w") as z:
        for name, data in parts.items():
            z.writestr(name, data)
    assert [lt.test for lt in read_workbook(path).loci] == ["A", "B"]  # row 8 is empty, not an error


def test_a_sheet_with_more_rows_than_a_tester_exports_is_refused(tmp_path, monkeypatch):
    import silocheck.labdata.workbook as workbook

    monkeypatch.setattr(workbook, "MAX_ROWS", 5)
    message = _error(_write(tmp_path))
    assert message.startswith("sheet 'Yield loci' has 6 rows below its header: expected at most 5")
