"""Read scene files (TOML) into :class:`~silocheck.models.Scene`: the unit boundary.

``[material] name = "wheat"`` starts from a library entry through the shared material
database; the other ``[material]`` fields override it, and the provenance of every field taken
from the library is kept in ``material.provenance``.

Whatever the file holds, reading it either gives a scene or raises a :class:`SceneError` of
one sentence that says what is wrong and where: a path that is not a regular file or too large
a file, the encoding (UTF-8 with or without a BOM, and UTF-16 or UTF-32 with a BOM, are read;
UTF-16/32 without a BOM and Latin-1 are recognised and named), a TOML syntax error (a key given
twice is named), too deep a nesting, a table name that is not known (with the closest valid
one), a number that is not finite, or a value out of its range.
"""

from __future__ import annotations

import codecs
import difflib
import math
import re
import stat
import sys
import tomllib
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from silocheck.errors import SceneError
from silocheck.materials import MaterialDatabase
from silocheck.messages import cut, format_validation_error, toml_key, toml_repr
from silocheck.models.scene import Scene

#: Deepest nesting of arrays and tables a scene may use (the deepest real one, a time flow
#: function, is 4 levels).
MAX_DEPTH = 16
#: Largest scene file read [bytes].
MAX_BYTES = 10_000_000

_BOMS = ((codecs.BOM_UTF32_LE, "utf-32"), (codecs.BOM_UTF32_BE, "utf-32"), (codecs.BOM_UTF8, "utf-8-sig"), (codecs.BOM_UTF16_LE, "utf-16"), (codecs.BOM_UTF16_BE, "utf-16"))


#: Bytes looked at to recognise UTF-16 or UTF-32 without a BOM by its NUL bytes.
_SAMPLE = 4096
#: Control bytes a text file does not hold (tab, line feed, form feed and carriage return are text).
_CONTROL = re.compile(rb"[\x00-\x08\x0b\x0e-\x1f\x7f]")
#: An undecodable byte, after decoding with errors="surrogateescape".
_ESCAPED = re.compile("[\udc80-\udcff]")
_SAVE_AS = "in most editors: Save as, Encoding UTF-8"


def decode_scene_bytes(data: bytes, name: str) -> str:
    """The text of a scene file: UTF-8 (a BOM is allowed), or UTF-16/UTF-32 recognised by their BOM.

    >>> decode_scene_bytes("title = 'Silo für Weizen'".encode("utf-16"), "s.toml")
    "title = 'Silo für Weizen'"
    """
    for bom, codec in _BOMS:
        if data.startswith(bom):
            try:
                return data.decode(codec)
            except UnicodeDecodeError as exc:
                raise SceneError(f"scene file {name} starts with a {codec.upper().replace('-SIG', '')} byte-order mark but is not valid {codec.upper()}: {exc.reason}") from None
    wide = wide_encoding(data)
    if wide is not None:
        raise SceneError(f"scene file {name} is {wide} text without a byte-order mark, not UTF-8; save the file as UTF-8 ({_SAVE_AS})")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        guess = " (it looks like Latin-1/Windows-1252, e.g. a ü or ° typed in an older editor)" if looks_like_latin1(data) else ""
        raise SceneError(
            f"scene file {name} is not UTF-8 text: byte 0x{data[exc.start]:02x} at line {line}, column {column} (byte offset {exc.start}) is not valid UTF-8{guess}; "
            f"save the file as UTF-8 ({_SAVE_AS})"
        ) from None


def wide_encoding(data: bytes) -> str | None:
    """'UTF-16 LE' (or BE, or UTF-32 LE/BE) when the NUL bytes show that encoding without a BOM, else None.

    Text in UTF-16 has a 0 in every other byte (the high byte of each ASCII character), text in
    UTF-32 three zeros in every four bytes.

    >>> wide_encoding("a = 1".encode("utf-16-le")), wide_encoding("a = 1".encode("utf-32-be")), wide_encoding(b"a = 1")
    ('UTF-16 LE', 'UTF-32 BE', None)
    """
    sample = data[:_SAMPLE]
    if b"\x00" not in sample or len(sample) < 4:
        return None
    quads = [sample[i : len(sample) - len(sample) % 4 : 4].count(0) / (len(sample) // 4) for i in range(4)]
    if min(quads[1:]) >= 0.9 and quads[0] < 0.5:
        return "UTF-32 LE"
    if min(quads[:3]) >= 0.9 and quads[3] < 0.5:
        return "UTF-32 BE"
    even, odd = sample[0::2].count(0) / len(sample[0::2]), sample[1::2].count(0) / len(sample[1::2])
    if odd >= 0.7 and even < 0.3:
        return "UTF-16 LE"
    if even >= 0.7 and odd < 0.3:
        return "UTF-16 BE"
    return None


def looks_like_latin1(data: bytes) -> bool:
    """True when the bytes that are not UTF-8 are all letters or signs of Latin-1 (>= 0xA0, e.g. ü, °) in an otherwise text-like file.

    >>> looks_like_latin1("Silo für Weizen, 20 °".encode("latin-1")), looks_like_latin1(b"\\x00\\x81\\xfc"), looks_like_latin1(b"\\xed\\xa0\\x80")
    (True, False, False)
    """
    if _CONTROL.search(data):
        return False
    bad = _ESCAPED.findall(data.decode("utf-8", errors="surrogateescape"))
    return bool(bad) and all(ord(c) - 0xDC00 >= 0xA0 for c in bad)


def parse_toml(text: str, name: str) -> dict[str, Any]:
    """Parse TOML, with errors that name the line and, for a key given twice, the key."""
    try:
        data = tomllib.loads(text)
    except RecursionError:
        raise SceneError(f"scene file {name} nests arrays or tables too deeply to read (a scene needs at most {MAX_DEPTH} levels)") from None
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"scene file {name} is not valid TOML: {_toml_message(str(exc), text)}") from None
    except ValueError as exc:  # a whole number beyond Python's limit for reading one from text
        if "digits" not in str(exc):
            raise
        digits = f"more than {sys.get_int_max_str_digits()} digits{_long_number_line(text)}"
        raise SceneError(f"scene file {name} has a whole number of {digits}: numbers beyond 1e300 are not allowed in a scene") from None
    depth = _depth(data)
    if depth > MAX_DEPTH:
        raise SceneError(f"scene file {name} nests arrays or tables {depth} levels deep; a scene needs at most {MAX_DEPTH}")
    return data


def _long_number_line(text: str) -> str:
    """' (line N)' of the first number too long to read, or ''."""
    digits = re.search(rf"[0-9_]{{{sys.get_int_max_str_digits()},}}", text)
    return f" (line {text.count(chr(10), 0, digits.start()) + 1})" if digits else ""


def _toml_message(message: str, text: str) -> str:
    where = re.search(r"\(at line (\d+), column (\d+)\)", message)
    line_no = int(where.group(1)) if where else None
    line = text.splitlines()[line_no - 1] if line_no and line_no <= len(text.splitlines()) else ""
    if message.startswith("Cannot overwrite a value") and line.strip().startswith("["):
        table = cut(line.strip().strip("[]").strip())
        return f"[{table}] is a table here, but {table} is already given a value above (line {line_no}): keep one of them"
    if message.startswith("Cannot overwrite a value") and "=" in line:
        key = cut(line.split("=", 1)[0].strip().strip("\"'"))
        return f"{key} is given twice (again at line {line_no}): keep one of them"
    declared = re.match(r"Cannot declare \((.*)\) twice", message)
    if declared:
        table = cut(".".join(p.strip().strip("'\"") for p in declared.group(1).split(",") if p.strip()))
        return f"the table [{table}] is given twice (again at line {line_no}): merge the two"
    if message.startswith("Invalid statement") and line.lstrip().startswith("\ufeff"):
        return "the file starts with a stray byte-order mark"
    return message + (f": {toml_repr(line.strip())}" if line.strip() else "")


def _depth(value: Any, level: int = 0) -> int:
    if level > MAX_DEPTH:
        return level
    if isinstance(value, dict):
        return max((_depth(v, level + 1) for v in value.values()), default=level + 1)
    if isinstance(value, list):
        return max((_depth(v, level + 1) for v in value), default=level + 1)
    return level


def non_finite_fields(value: Any, path: str = "") -> list[str]:
    """Dotted paths of every NaN or infinite number (TOML allows ``nan`` and ``inf``).

    >>> non_finite_fields({"options": {"janssen": {"K": float("nan")}}, "x": [1.0, float("inf")]})
    ['options.janssen.K', 'x[1]']
    """
    if isinstance(value, float) and not math.isfinite(value):
        return [path]
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 1e300:
        return [path]
    if isinstance(value, dict):
        return [p for k, v in value.items() for p in non_finite_fields(v, f"{path}.{toml_key(k)}" if path else toml_key(k))]
    if isinstance(value, list):
        return [p for i, v in enumerate(value) for p in non_finite_fields(v, f"{path}[{i}]")]
    return []


def resolve_material(table: dict[str, Any], db: MaterialDatabase) -> dict[str, Any]:
    """Merge a ``[material]`` table over the library entry it names (if any)."""
    name = table.get("name")
    if name is None:
        return dict(table)
    if not isinstance(name, str):
        raise SceneError(f"material.name = {toml_repr(name)} must be a text name such as 'wheat'")
    entry = db.get(name)
    defaults, provenance = entry.design_values()
    merged = {**defaults, **table}
    missing = [f for f in ("weight_density", "internal_friction_angle") if f not in merged]
    if missing and entry.status == "measured":
        raise SceneError(
            f"material {toml_repr(entry.qualified_id)} ({entry.reference or entry.source}) gives no "
            f"{' and no '.join(_MEASURED[m] for m in missing)}: set {' and '.join('material.' + m for m in missing)} in the scene"
        )
    if missing:
        raise SceneError(
            f"material {toml_repr(entry.qualified_id)} gives typical ranges only ({entry.source}), not design values: "
            f"set {' and '.join('material.' + m for m in missing)} in the scene"
        )
    merged["provenance"] = {k: v for k, v in provenance.items() if k not in table}
    merged["name"] = entry.qualified_id
    if "source" not in table:
        merged["source"] = entry.source
        merged["provenance"]["source"] = f"the entry {entry.qualified_id}"
    return merged


#: What an imported material lacks when a scene field is missing, in the words of the test data.
_MEASURED = {
    "weight_density": "bulk density (none on the Material sheet, the Density sheet or the Flow function sheet)",
    "internal_friction_angle": "angle of internal friction (no yield locus reduced, and no phi column on the Flow function sheet)",
}


def resolve_wall(table: dict[str, Any], material: dict[str, Any], db: MaterialDatabase) -> dict[str, Any]:
    """Fill a ``[wall]`` table from the wall test of ``wall.surface`` of the scene's material.

    The fitted wall yield locus tau_w = c_w + sigma_w tan(phi_w') gives ``friction_angle`` =
    phi_w' and ``adhesion`` = c_w, so that each method can take the secant angle
    atan(tau_w/sigma_w) at its own wall normal stress (jenike: at the outlet); a negative fitted
    intercept is not an adhesion, so the locus is then taken through the origin at the slope
    angle. The two are one measured locus: a table that gives ``friction_angle`` or ``adhesion``
    takes neither from the test (the scene's wall is then as given, with adhesion 0 unless
    given), so that no locus is made that nobody measured.
    """
    surface_name = table["surface"]
    if not isinstance(surface_name, str) or not surface_name.strip():
        raise SceneError(f"wall.surface = {toml_repr(surface_name)} must name a wall surface of a wall friction test, e.g. 'stainless 2B'")
    if material.get("name") is None:
        raise SceneError("wall.surface names a wall test of the material, so the scene needs material.name (an imported material)")
    entry = db.get(material["name"])
    surface = entry.wall_surface(surface_name)
    merged = dict(table)
    prov: dict[str, str] = {}
    where = f"wall test {surface.name!r} of {entry.qualified_id} ({entry.reference or entry.source})" + (f", {surface.basis}" if surface.basis else "")
    low, high = surface.normal_stress_range
    if surface.slope_angle <= 0.0:
        raise SceneError(
            f"wall.surface = {surface_name!r}: the wall test {surface.name!r} of {entry.qualified_id} ({surface.basis or 'its rows'}) has a "
            f"falling or flat fitted locus (slope {surface.slope_angle:.3g} deg), which gives no wall friction angle: check the test, "
            "or give wall.friction_angle instead of wall.surface"
        )
    if "friction_angle" not in table and "adhesion" not in table:  # one measured locus: both or neither
        merged["friction_angle"] = surface.slope_angle
        prov["friction_angle"] = f"{where}: slope angle phi_w' = {surface.slope_angle:.4g} deg of the fitted wall yield locus, sigma_w {low:.3g}-{high:.3g} kPa"
        merged["adhesion"] = max(surface.adhesion, 0.0)
        prov["adhesion"] = f"{where}: intercept c_w = {surface.adhesion:.4g} kPa" + (
            " is negative, so the locus is taken through the origin (c_w = 0)" if surface.adhesion < 0 else ""
        )
        if "normal_stress_range" not in table:
            merged["normal_stress_range"] = [low, high]
            prov["normal_stress_range"] = f"{where}: the wall normal stresses measured"
    if "name" not in table:
        merged["name"] = surface.name
        prov["name"] = f"{where}"
    merged["provenance"] = prov
    return merged


#: Scene fields that are written by silocheck, not by users.
_INTERNAL_FIELDS = ("source_path",)


def scene_from_dict(data: dict[str, Any], db: MaterialDatabase, source_path: str | None = None) -> Scene:
    """Build a scene from parsed TOML (display units), with errors naming the field."""
    if not isinstance(data, dict):
        raise SceneError("a scene is a TOML document of tables ([material], [wall], [bunker], ...)")
    data = dict(data)
    valid = [f for f in Scene.model_fields if f not in _INTERNAL_FIELDS]
    for key in data:
        if key not in valid:
            close = difflib.get_close_matches(str(key), valid, n=1, cutoff=0.6)
            if isinstance(data[key], dict):
                hint = f"did you mean [{close[0]}]?" if close else f"the tables are: {', '.join(f'[{v}]' for v in valid if v != 'title')}"
                raise SceneError(f"unknown table [{toml_key(key)}]; {hint}")
            raise SceneError(f"{toml_key(key)} is not a known field; valid fields here: {', '.join(valid)}" + (f"; did you mean {close[0]}?" if close else ""))
    bad = non_finite_fields(data)
    if bad:
        raise SceneError(f"{bad[0]} is not a finite number (nan, inf and numbers beyond 1e300 are not allowed in a scene)")
    if not isinstance(data.get("material"), dict):
        raise SceneError("the scene has no [material] table: give at least weight_density (kN/m^3) and internal_friction_angle (deg), or a library name")
    data["material"] = resolve_material(data["material"], db)
    if isinstance(data.get("wall"), dict) and data["wall"].get("surface") is not None:
        data["wall"] = resolve_wall(data["wall"], data["material"], db)
    if source_path is not None:
        data["source_path"] = source_path
    try:
        return Scene.model_validate(data)
    except ValidationError as exc:
        raise SceneError(format_validation_error(exc, model=Scene)) from None
    except RecursionError:
        raise SceneError(f"the scene nests arrays or tables too deeply to read (at most {MAX_DEPTH} levels)") from None


def load_scene(path: str | Path, db: MaterialDatabase) -> Scene:
    """Read a scene file.

    Raises
    ------
    SceneError
        The file is missing, unreadable, not a regular file (a folder, device or FIFO), larger
        than :data:`MAX_BYTES`, not UTF-8 (or UTF-16/32 with a BOM), not valid TOML (with the
        line), or fails validation.
    """
    p = Path(path)
    try:
        mode = p.stat().st_mode
        if stat.S_ISDIR(mode):
            raise SceneError(f"scene file {p} is a folder: give the path of a .toml file")
        if not stat.S_ISREG(mode):
            raise SceneError(f"scene file {p} is {_file_kind(mode)}, not a regular file: give the path of a .toml file")
        with open(p, "rb") as f:  # one byte more than the limit at most, whatever its size was said to be
            data = f.read(MAX_BYTES + 1)
    except OSError as exc:
        raise SceneError(f"cannot read scene file {p}: {exc.strerror or exc}") from None
    if len(data) > MAX_BYTES:
        raise SceneError(f"scene file {p} is larger than {MAX_BYTES // 1_000_000} MB: a scene is a short text file")
    return scene_from_dict(parse_toml(decode_scene_bytes(data, str(p)), str(p)), db, str(p))


def read_scene_stream(stream, db: MaterialDatabase, name: str = "<stdin>") -> Scene:
    """Read a scene from a binary stream (``silocheck run -`` reads standard input), with the file's limits and checks."""
    data = stream.read(MAX_BYTES + 1)
    if len(data) > MAX_BYTES:
        raise SceneError(f"scene from {name} is larger than {MAX_BYTES // 1_000_000} MB: a scene is a short text file")
    if not data.strip():
        raise SceneError(f"no scene on {name}: pipe a scene file in, e.g. 'silocheck run - < scene.toml'")
    return scene_from_dict(parse_toml(decode_scene_bytes(data, name), name), db, "(standard input)" if name == "<stdin>" else name)


def _file_kind(mode: int) -> str:
    """What a path that is not a regular file is, e.g. 'a character device' (/dev/zero)."""
    kinds = (
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISFIFO, "a named pipe (FIFO)"),
        (stat.S_ISSOCK, "a socket"),
    )
    return next((what for test, what in kinds if test(mode)), "a special file")
