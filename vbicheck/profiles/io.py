"""Reading and writing profile files: CSV, ERD, and PSD tables.

* **CSV**: a header row naming a ``distance`` column and one or more
  ``elevation`` columns (``elevation``, ``elevation left``, ``elevation_right``
  ...), each optionally with its unit in brackets: ``distance [m]``,
  ``elevation [mm]``. Without a unit, m (or the unit option). Delimiter comma,
  semicolon, tab or blanks. Other columns are ignored.
* **ERD** (UMTRI/RoadRuf text format): line 1 ``ERDFILEV2.00``; line 2 a comma
  list whose field 1 is the number of channels, field 2 the samples per channel
  and field 6 the sample interval in ``XUNITS``; keyword lines (``TITLE``,
  ``UNITSNAM`` one unit per channel, ``XUNITS``) up to ``END``; then one row of
  numbers per sample, one column per channel (wheel paths). Binary ERD data
  and scale-factor keywords are refused rather than guessed.
* **PSD table** (``[surface] psd``): CSV with ``frequency [cycles/m]`` or
  ``frequency [rad/m]`` and ``psd [m^3]`` (per unit of the frequency column;
  ``m^2/(cycles/m)``, ``mm^2/(rad/m)`` ... are also understood).

Every defect is an :class:`~vbicheck.errors.InputError` with one line naming
the file, the place and the fix.
"""

from __future__ import annotations

import contextlib
import contextvars
import csv
import io
import re
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from ..core.profile import Profile, check_plausible
from ..errors import InputError

DISTANCE_UNITS = {"m": 1.0, "km": 1000.0, "cm": 0.01, "mm": 0.001, "ft": 0.3048, "in": 0.0254}
ELEVATION_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "um": 1e-6, "µm": 1e-6, "in": 0.0254,
                   "ft": 0.3048}
FREQUENCY_UNITS = {"cycles/m": 1.0, "1/m": 1.0, "c/m": 1.0, "rad/m": 1.0 / (2.0 * np.pi)}
#: placement of a sample off the uniform grid that is still rounding [fraction of the interval]
GRID_TOLERANCE = 0.05
#: a step longer than this many sample intervals is a gap [-]
GAP_FACTOR = 1.5
#: largest profile or PSD file read (40 km at 25 mm in CSV is about 30 MB) [bytes]
MAX_FILE_BYTES = 200_000_000


#: False while a case file's referenced files are read (:func:`not_quoting`): messages
#: then never repeat the file's text (a header, a cell, a unit), only what was expected,
#: row and column numbers and counts, so that a case naming a file it should not (a
#: submission with ``profiles = ["/etc/shadow"]``) cannot print its content.
_QUOTE: contextvars.ContextVar[bool] = contextvars.ContextVar("quote", default=True)


@contextlib.contextmanager
def not_quoting() -> Iterator[None]:
    """Within it, the readers' messages quote nothing of the file (:data:`_QUOTE`)."""
    token = _QUOTE.set(False)
    try:
        yield
    finally:
        _QUOTE.reset(token)


def _quoting() -> bool:
    return _QUOTE.get()


def _split_header(cell: str) -> tuple[str, str | None]:
    """``"elevation [mm]"`` -> ("elevation", "mm"); brackets or parentheses."""
    cell = cell.strip().strip('"').strip()
    m = re.match(r"^(.*?)\s*\[(.*)\]\s*$", cell) or re.match(r"^(.*?)\s*\((.*)\)\s*$", cell)
    if m:
        return m.group(1).strip().lower(), m.group(2).strip()
    return cell.lower(), None


def _unit(source: str, column: str, given: str | None, option: str | None,
          table: dict[str, float], index: int | None = None) -> float:
    """The factor of a column's unit (``index``: its 0-based column, named instead of its
    header text when not quoting)."""
    if not _quoting():
        where = f"column {index + 1}" if index is not None else column  # ERD: a keyword
        unit = given if given is not None else (option if option is not None else "m")
        if unit not in table:
            raise InputError(f"{source}: {where} states a unit that is not one of "
                             f"{', '.join(table)}")
        return table[unit]
    if given is not None and option is not None and given != option:
        raise InputError(f"{source}: column {column!r} says [{given}] but the option says "
                         f"{option!r}; drop one of them")
    unit = given if given is not None else (option if option is not None else "m")
    if unit not in table:
        raise InputError(f"{source}: column {column!r} has unit {unit!r}; use one of "
                         f"{', '.join(table)}")
    return table[unit]


def _delimiter(head: str) -> str | None:
    return next((d for d in (",", ";", "\t") if d in head), None)


def _fast_numbers(text: str, row0: int, cols: list[int]) -> np.ndarray | None:
    """All columns ``cols`` below the header by numpy's C parser, or None when any cell
    is not a finite number (then :func:`_numbers` names it)."""
    lines = text.splitlines()
    head = lines[row0 - 2]
    try:
        # (a file with a header only: numpy warns "input contained no data" on stderr
        # before our own one line; the empty result is refused below)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            data = np.loadtxt(io.StringIO("\n".join(lines[row0 - 1:])),
                              delimiter=_delimiter(head), usecols=cols, ndmin=2,
                              quotechar='"', dtype=float)
    except (ValueError, IndexError):
        return None
    if data.shape[0] == 0 or not np.all(np.isfinite(data)):
        return None
    return data.T.copy()


def _rows(text: str, source: str, header_only: bool = False
          ) -> tuple[list[str], list[list[str]], int]:
    lines = text.splitlines()
    first = next((i for i, ln in enumerate(lines) if ln.strip()), None)
    if first is None:
        raise InputError(f"{source}: the file is empty")
    head = lines[first]
    delim = _delimiter(head)
    body = [] if header_only else lines[first + 1:]
    if delim is None:
        return head.split(), [ln.split() for ln in body], first + 2
    rd = csv.reader(io.StringIO("\n".join([head, *body])), delimiter=delim)
    rows = list(rd)
    return rows[0], rows[1:], first + 2


def _numbers(rows: list[list[str]], cols: list[int], names: list[str], row0: int,
             source: str) -> np.ndarray:
    try:  # fast path; the loop below finds and names the first bad cell
        data = np.array([[row[c] for c in cols] for row in rows], dtype=float).T.reshape(
            len(cols), len(rows))
        if np.all(np.isfinite(data)):
            return data
    except (ValueError, IndexError):
        pass
    data = np.empty((len(cols), len(rows)))
    for r, row in enumerate(rows):
        for j, c in enumerate(cols):
            cell = row[c].strip() if c < len(row) else ""
            quote = _quoting()
            col = repr(names[j]) if quote else f"{c + 1}"
            try:
                data[j, r] = float(cell)
            except ValueError:
                what = ("is empty" if not cell else f"is {cell!r}, not a number" if quote
                        else "is not a number")
                raise InputError(f"{source}: row {row0 + r}, column {col} {what}; "
                                 "fill or cut the drop-outs") from None
            if not np.isfinite(data[j, r]):
                what = f"is {cell!r}" if quote else "is not a finite number"
                raise InputError(f"{source}: row {row0 + r}, column {col} {what}; "
                                 "fill or cut the drop-outs") from None
    return data


def uniform_grid(x: np.ndarray, source: str, row0: int = 2) -> tuple[float, float]:
    """(start, interval) of distances ``x``; raise on a decrease, a gap or an irregular
    grid (more than :data:`GRID_TOLERANCE` of an interval off).

    Parameters
    ----------
    x : numpy.ndarray
        Distances. [m]
    source : str
        File name, for messages.
    row0 : int
        Row number of the first sample, for messages.

    Returns
    -------
    start, interval : float
        First distance and sample interval. [m]
    """
    if x.size < 2:
        raise InputError(f"{source}: {x.size} sample{'' if x.size == 1 else 's'}; a profile "
                         "needs at least 8")
    d = np.diff(x)
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        i = int(bad[0])
        raise InputError(f"{source}: distance does not increase at row {row0 + i + 1} "
                         f"({x[i]:g} m then {x[i + 1]:g} m); sort the rows or remove repeats")
    h = float(np.median(d))
    gap = np.flatnonzero(d > GAP_FACTOR * h)
    if gap.size:
        i = int(gap[0])
        raise InputError(f"{source}: gap in distance between {x[i]:g} m and {x[i + 1]:g} m "
                         f"(sample interval {h:g} m); fill the gap or split the file there")
    step = (x[-1] - x[0]) / (x.size - 1)
    off = np.abs(x - (x[0] + step * np.arange(x.size)))
    if off.max() > GRID_TOLERANCE * step:
        i = int(np.argmax(off))
        raise InputError(f"{source}: distance is not uniformly sampled (row {row0 + i}, "
                         f"{x[i]:g} m, is {off[i]:.3g} m off the {step:.4g} m grid); "
                         "resample to a uniform interval")
    return float(x[0]), float(step)


def read_csv(path: str | Path, distance_unit: str | None = None,
             elevation_unit: str | None = None) -> Profile:
    """Profile from a CSV file (see the module text); units as stated or m."""
    src = Path(path).name
    text = _text(path)
    header, rows, row0 = _rows(text, src, header_only=True)
    parsed = [_split_header(c) for c in header]
    dcols = [i for i, (n, _) in enumerate(parsed) if n == "distance"]
    ecols = [i for i, (n, _) in enumerate(parsed) if re.fullmatch(r"elevation([ _-].*)?", n)]
    found = (", ".join(repr(c.strip()) for c in header) if _quoting() else
             f"{len(header)} column(s), {len(dcols)} named distance, {len(ecols)} elevation")
    if len(dcols) != 1 or not ecols:
        raise InputError(f"{src}: the header needs one 'distance' and at least one 'elevation' "
                         f"column (found {found}); e.g. 'distance [m],elevation [mm]'")
    names = [header[i].strip() for i in (dcols[0], *ecols)]
    data = _fast_numbers(text, row0, [dcols[0], *ecols])
    if data is None:  # the slow path finds and names the first bad cell
        _, rows, row0 = _rows(text, src)
        rows = [r for r in rows if any(c.strip() for c in r)]
        data = _numbers(rows, [dcols[0], *ecols], names, row0, src)
    fx = _unit(src, names[0], parsed[dcols[0]][1], distance_unit, DISTANCE_UNITS, dcols[0])
    fz = [_unit(src, names[1 + j], parsed[c][1], elevation_unit, ELEVATION_UNITS, c)
          for j, c in enumerate(ecols)]
    start, step = uniform_grid(data[0] * fx, src, row0)
    z = data[1:] * np.asarray(fz)[:, None]
    channels = tuple(re.sub(r"^elevation[ _-]*", "", parsed[c][0]) or "elevation" for c in ecols)
    prof = Profile(z, step, start, channels, src)
    check_plausible(prof, in_case=not _quoting())
    return prof


def read_erd(path: str | Path) -> Profile:
    """Profile from an ERD text file (see the module text)."""
    src = Path(path).name
    lines = _text(path).splitlines()
    if not lines or not lines[0].strip().upper().startswith("ERDFILEV2"):
        raise InputError(f"{src}: line 1 is not 'ERDFILEV2.00', so this is not an ERD file")
    fields = [t.strip() for t in (lines[1] if len(lines) > 1 else "").split(",") if t.strip()]
    try:
        n_chan, n_samp, dx = int(fields[0]), int(fields[1]), float(fields[5])
    except (IndexError, ValueError):
        raise InputError(f"{src}: line 2 must be a comma list with the channel count, sample "
                         "count and (6th) sample interval"
                         + (f", not {lines[1:2]!r}" if _quoting() else "")) from None
    keys: dict[str, list[str]] = {}
    end = None
    for i, ln in enumerate(lines[2:], start=2):
        if ln.strip().upper() == "END":
            end = i
            break
        if ln.strip():
            parts = ln.split()
            keys[parts[0].upper().rstrip(":")] = parts[1:]
    if end is None:
        raise InputError(f"{src}: no END line closes the ERD header")
    # scale factors, one per channel, separated by blanks or commas ("1.0,0.5")
    scale = [t for k, vals in keys.items() if k.startswith("SCALFACT")
             for v in vals for t in v.split(",") if t.strip()]
    try:
        factors = [float(t) for t in scale]
    except ValueError:
        raise InputError(f"{src}: SCALFACT"
                         + (f" {' '.join(scale)!r}" if _quoting() else "")
                         + ": the scale factors must be numbers, one per channel") from None
    if any(f != 1.0 for f in factors):
        raise InputError(f"{src}: SCALFACT keyword: scale factors are not supported; "
                         "export the profile in engineering units")
    units = keys.get("UNITSNAM")
    if units is None:
        raise InputError(f"{src}: the header has no UNITSNAM line (one elevation unit per "
                         "channel, e.g. 'UNITSNAM mm mm')")
    if len(units) != n_chan:
        found = f"{units!r}" if _quoting() else f"{len(units)}"
        raise InputError(f"{src}: UNITSNAM must give one unit per channel ({n_chan}), found "
                         f"{found}")
    xunit = (keys.get("XUNITS") or [None])[0]
    if xunit is None:
        raise InputError(f"{src}: the header has no XUNITS line (unit of the sample interval)")
    fx = _unit(src, "XUNITS", xunit.lower(), None, DISTANCE_UNITS)
    fz = [_unit(src, f"UNITSNAM[{j + 1}]", u.lower(), None, ELEVATION_UNITS)
          for j, u in enumerate(units)]
    body = [ln.split() for ln in lines[end + 1:] if ln.strip()]
    if not body and Path(str(path) + ".bin").exists():
        raise InputError(f"{src}: binary ERD data ({src}.bin) is not supported; export as text")
    if len(body) != n_samp:
        raise InputError(f"{src}: the header announces {n_samp} samples, the data hold "
                         f"{len(body)} rows")
    bad = next((i for i, r in enumerate(body) if len(r) != n_chan), None)
    if bad is not None:
        raise InputError(f"{src}: data row {bad + 1} has {len(body[bad])} values, not {n_chan}")
    names = (keys.get("SHORTNAM") if len(keys.get("SHORTNAM", [])) == n_chan
             else [f"channel {j + 1}" for j in range(n_chan)])
    data = _numbers(body, list(range(n_chan)), names, end + 2, src)
    prof = Profile(data * np.asarray(fz)[:, None], dx * fx, 0.0, tuple(names), src)
    check_plausible(prof, in_case=not _quoting())
    return prof


def read_profile(path: str | Path, distance_unit: str | None = None,
                 elevation_unit: str | None = None) -> Profile:
    """A CSV or ERD profile (ERD recognised by its first line)."""
    text = _text(path)
    if text.lstrip().upper().startswith("ERDFILEV2"):
        if distance_unit or elevation_unit:
            raise InputError(f"{Path(path).name}: an ERD file states its units (XUNITS, "
                             "UNITSNAM); drop the unit options")
        return read_erd(path)
    return read_csv(path, distance_unit, elevation_unit)


def read_psd_table(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """A PSD table: angular frequency Omega [rad/m] and one-sided G(Omega) [m^3 per rad/m]."""
    src = Path(path).name
    header, rows, row0 = _rows(_text(path), src)
    parsed = [_split_header(c) for c in header]
    fcol = [i for i, (n, _) in enumerate(parsed) if n == "frequency"]
    pcol = [i for i, (n, _) in enumerate(parsed) if n == "psd"]
    if len(fcol) != 1 or len(pcol) != 1:
        raise InputError(f"{src}: a PSD table needs a 'frequency [cycles/m]' (or [rad/m]) and "
                         "a 'psd [m^3]' column")
    funit, punit = parsed[fcol[0]][1], parsed[pcol[0]][1]
    if funit not in FREQUENCY_UNITS:
        shown = f" {funit!r}" if _quoting() else ""
        raise InputError(f"{src}: frequency unit{shown} not understood; state it as "
                         "[cycles/m] or [rad/m]")
    per = "rad/m" if funit == "rad/m" else "cycles/m"
    m = re.fullmatch(r"(m|mm|cm)(?:\^?3|\^?2\s*/\s*\((cycles/m|rad/m|1/m|c/m)\))", punit or "")
    if not m or (m.group(2) and FREQUENCY_UNITS[m.group(2)] != FREQUENCY_UNITS[funit]):
        shown = f" {punit!r}" if _quoting() else ""
        raise InputError(f"{src}: psd unit{shown} not understood; use [m^3] or [m^2/({per})] "
                         "(per unit of the frequency column)")
    base = {"m": 1.0, "cm": 0.01, "mm": 0.001}[m.group(1)]
    scale = base**2 if m.group(2) else base**3  # L^2/(1/m) or L^3
    rows = [r for r in rows if any(c.strip() for c in r)]
    data = _numbers(rows, [fcol[0], pcol[0]], ["frequency", "psd"], row0, src)
    f = data[0] * FREQUENCY_UNITS[funit]  # cycles/m
    g = data[1] * scale  # per unit of the column
    if funit != "rad/m":
        g = g / (2.0 * np.pi)  # Gd(n) dn = G(Omega) dOmega
    # before any logarithm (the log-log interpolation and the reference value): a value
    # <= 0 or a frequency not increasing is refused here, in one line, not as a numpy
    # RuntimeWarning printed ahead of the error
    if not (f.size >= 2 and f[0] > 0 and np.all(np.diff(f) > 0)):
        raise InputError(f"{src}: PSD frequencies must be > 0 and increasing, at least 2 rows")
    bad = np.flatnonzero(~(g > 0))
    if bad.size:
        raise InputError(f"{src}: PSD values must be > 0 (log-log interpolation); "
                         f"{bad.size} of {g.size} are not, the first at data row {bad[0] + 1}")
    return 2.0 * np.pi * f, g


def write_csv(path: str | Path, x: np.ndarray, z: np.ndarray) -> None:
    """Write distance [m] and elevation [m] as CSV, elevations in mm
    (header ``distance [m],elevation [mm]``, 6 decimals: 1 nm)."""
    lines = ["distance [m],elevation [mm]"]
    lines += [f"{a:.6f},{b * 1000.0:.6f}" for a, b in zip(x, z, strict=True)]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def _text(path: str | Path) -> str:
    from ..safeio import UnreadableFileError, read_capped

    p = Path(path)
    try:
        raw = read_capped(p, MAX_FILE_BYTES, "profile file")
    except UnreadableFileError as exc:
        raise InputError(f"{p.name}: {exc.detail}") from None
    if b"\x00" in raw[:4096]:
        raise InputError(f"{p.name}: binary data, not a text profile (CSV or ERD)")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{p.name}: not UTF-8 text") from None
