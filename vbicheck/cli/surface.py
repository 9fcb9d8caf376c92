"""``vbicheck surface classify FILE`` and ``vbicheck surface generate``: measured and
synthetic road profiles (ISO 8608 spectrum, class, IRI)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from . import output
from .params import seed_option

surface_app = typer.Typer(no_args_is_help=True, add_completion=False, rich_markup_mode=None,
                          help="Road profiles: classify a measured profile, generate a "
                               "synthetic one.")


def _band(text: str | None, default: tuple[float, float]) -> tuple[float, float]:
    from ..errors import InputError

    if text is None:
        return default
    try:
        lo, hi = (float(t) for t in text.split(":"))
    except ValueError:
        raise InputError(
            f"--band: {text!r} must be LOW:HIGH in cycles/m, e.g. 0.011:2.83"
        ) from None
    if not (0 < lo < hi):
        raise InputError(f"--band: {text!r} must satisfy 0 < LOW < HIGH (cycles/m)")
    return lo, hi


def _report(result) -> str:
    lines = [f"{result.profile.source}: {result.profile.length:g} m at "
             f"{result.profile.spacing:g} m, {len(result.channels)} channel(s); fit band "
             f"{result.band[0]:g}-{result.band[1]:g} cycles/m "
             f"(wavelengths {1 / result.band[1]:.3g}-{1 / result.band[0]:.3g} m)"]
    from ..profiles.classify import LEVEL

    rows = []
    for ch in result.channels:
        f = ch.fit
        a, b = f.interval(LEVEL)
        wa, wb = f.waviness_interval(LEVEL)
        # the value and its interval to the same decimals (".4g" printed 28.1 - 67.36)
        d = _decimals(f.gd_n0 * 1e6)
        rows.append([ch.name, f"{f.gd_n0 * 1e6:.{d}f}", f"{a * 1e6:.{d}f} - {b * 1e6:.{d}f}",
                     f"{f.waviness:.3f}", f"{wa:.2f} - {wb:.2f}", f"{f.sd_omega0 * 1e6:.4g}",
                     ch.iso_class, ch.bridge_class, f"{ch.iri.overall:.3f}"])
    lines.append(output.table(
        ["channel", "Gd(n0) [1e-6 m^3]", f"{LEVEL:.0%} interval", "w", f"{LEVEL:.0%} interval",
         "Sd(1 rad/m) [1e-6 m^3]", "ISO 8608", "bridge (paper)", "IRI [m/km]"], rows))
    ch0 = result.channels[0]
    s = ch0.spectrum
    lines.append(f"PSD: Welch, Hann, {s.segment_length:.1f} m segments x {s.segments} "
                 f"(50 % overlap, {s.dof:.1f} degrees of freedom per line), one-sided, "
                 "Gd(n) per cycles/m; per rad/m G(Omega) = Gd(n) / (2 pi); n0 = 0.1 cycles/m")
    if any(ch.fit.reduced_chi2 > 2 for ch in result.channels):
        lines.append("note: the scatter about the fitted line is more than twice what "
                     "sampling explains; the profile is not a single power law (interval widened)")
    segs = [[f"{a:g}", f"{b:g}", *[f"{c.iri.values[i]:.3f}" for c in result.channels]]
            for i, (a, b) in enumerate(zip(ch0.iri.starts, ch0.iri.ends, strict=True))]
    ma = ch0.iri.moving_average
    ma_text = "250 mm moving average" if ma else "no moving average"
    lines.append(f"IRI (golden car, 80 km/h, {ma_text}), per segment [m/km]:")
    lines.append(output.table(["start [m]", "end [m]", *[c.name for c in result.channels]], segs))
    return "\n".join(lines)


@surface_app.command("classify")
def classify_cmd(
    file: Annotated[Path, typer.Argument(
        help="Profile: CSV (distance, elevation columns) or ERD.")],
    band: Annotated[str | None, typer.Option(
        "--band", help="Fit band LOW:HIGH in cycles/m (default ISO 8608 0.011:2.83).")] = None,
    segment: Annotated[float, typer.Option(
        "--segment", help="IRI segment length in m.")] = 100.0,
    plot: Annotated[Path | None, typer.Option(
        "--plot",
        help="Draw the PSD with the fit and the ISO class limits (.png or .svg).")] = None,
    json_out: Annotated[str | None, typer.Option(
        "--json", help="Write the results as JSON to a file, or - for stdout.")] = None,
    distance_unit: Annotated[str | None, typer.Option(
        "--distance-unit", help="Unit of the distance column if the header has none: m, km, "
                                "cm, mm, ft, in.")] = None,
    elevation_unit: Annotated[str | None, typer.Option(
        "--elevation-unit", help="Unit of the elevation columns if the header has none: m, cm, "
                                 "mm, um, in, ft.")] = None,
    no_moving_average: Annotated[bool, typer.Option(
        "--no-moving-average", help="Skip the 250 mm moving average of the IRI (for profiles "
                                    "the device has already smoothed).")] = False,
) -> None:
    """Estimate the ISO 8608 displacement PSD of a profile, fit Gd(n0) and w with a
    confidence interval, give the ISO 8608 and the bridge-surface class and the IRI."""
    from ..core.profile import ISO_BAND
    from ..errors import InputError
    from ..profiles.classify import classify
    from ..profiles.io import read_profile

    if not (segment > 0):
        raise InputError(f"--segment: {segment!r} must be a length > 0 m")
    output.check_outputs(inputs={"the profile": [file]}, json=json_out, plot=plot)
    prof = read_profile(file, distance_unit, elevation_unit)
    result = classify(prof, _band(band, ISO_BAND), segment, not no_moving_average,
                      band_name="--band" if band else "the band (ISO 8608's, or --band)")
    if plot is not None:
        from ..report.profile_figures import write_psd_plot

        write_psd_plot(result, plot)
    if json_out is not None:
        output.write_json(result.to_dict(), json_out)
        if json_out == "-":
            return
    typer.echo(_report(result))


#: largest synthetic profile ``generate`` writes [samples]: its inverse FFT runs over some
#: 64 profile lengths, so a sample costs about 4 kB of memory at the peak (measured: 2e6
#: samples 6.5 GB, 250 000 samples 1.2 GB for the whole process); 200 000 samples
#: (10 km at 0.05 m less one sample) stay near 1 GB
MAX_GENERATE_SAMPLES = 200_000
#: largest inverse FFT of ``generate`` [points]: its period is at least 1000 m, so a short
#: profile at a very fine spacing costs far more than its samples (1 m at 5 um: 2e8 points,
#: some 14 GB); about 70 bytes a point (measured: 12.8e6 points 0.7-1 GB)
MAX_GENERATE_FFT = 64 * MAX_GENERATE_SAMPLES
BYTES_PER_SAMPLE = 4_000


def _check_size(length: float, spacing: float) -> None:
    """Refuse a profile of more than :data:`MAX_GENERATE_SAMPLES` samples, or whose
    inverse FFT would have more than :data:`MAX_GENERATE_FFT` points, before anything is
    allocated."""
    from ..errors import InputError

    if not (math.isfinite(length) and math.isfinite(spacing) and spacing > 0 and length > 0):
        return  # synthetic_profile says what is wrong
    ratio = length / spacing
    if ratio + 1 > MAX_GENERATE_SAMPLES:
        samples = f"{int(round(ratio)) + 1}" if ratio < 1e15 else f"about {min(ratio, 1e308):.3g}"
        raise InputError(
            f"--length {length:g} m at --spacing {spacing:g} m: {samples} samples; at most "
            f"{MAX_GENERATE_SAMPLES} (about {BYTES_PER_SAMPLE // 1000} kB of memory each); use "
            "a shorter --length or a larger --spacing")
    from ..core.surface import GENERATOR_PERIOD, GENERATOR_PERIODS

    period = max(GENERATOR_PERIODS * length, GENERATOR_PERIOD)
    if period / spacing > MAX_GENERATE_FFT:
        raise InputError(
            f"--length {length:g} m at --spacing {spacing:g} m: the generator's inverse FFT "
            f"spans max({GENERATOR_PERIODS} x length, {GENERATOR_PERIOD:g} m) = {period:g} m, "
            f"{math.ceil(period / spacing)} points; at most {MAX_GENERATE_FFT} (about 70 "
            f"bytes each): use --spacing >= {period / MAX_GENERATE_FFT:.3g} m")


@surface_app.command("generate")
def generate_cmd(
    out: Annotated[Path, typer.Option("-o", "--output", help="CSV file to write.")],
    surface_class: Annotated[str | None, typer.Option(
        "--class",
        help="Surface class: iso-A ... iso-H or the paper's very-good ... poor.")] = None,
    gd_n0: Annotated[float | None, typer.Option(
        "--gd-n0", help="Gd(n0) in m^3 (per cycles/m, n0 = 0.1) instead of a class.")] = None,
    value: Annotated[str, typer.Option(
        "--class-value", help="Which value of the class band: mean (ISO), upper, lower.")] = "mean",
    waviness: Annotated[float, typer.Option("--waviness", help="Exponent w.")] = 2.0,
    length: Annotated[float, typer.Option(
        "--length", help=f"Profile length in m (at most {MAX_GENERATE_SAMPLES} samples: "
                         "length / spacing + 1).")] = 200.0,
    spacing: Annotated[float, typer.Option("--spacing", help="Sample interval in m.")] = 0.05,
    band: Annotated[str | None, typer.Option(
        "--band",
        help="PSD band LOW:HIGH in cycles/m (default 0.0025 to min(10, Nyquist)).")] = None,
    seed: Annotated[int, seed_option("Seed of the random phases.")] = 1,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write a synthetic profile with a known PSD (the Monte Carlo's generator)."""
    import numpy as np

    from ..core import surface as sf
    from ..errors import InputError
    from ..profiles.io import write_csv
    from ..safeio import staged
    from .casefiles import _refuse_existing  # the rule of init and schema

    if (surface_class is None) == (gd_n0 is None):
        raise InputError("give either --class or --gd-n0")
    _check_size(length, spacing)
    if str(out) == "-":
        raise InputError("--output -: a profile is written to a file; give a file name")
    _refuse_existing(out, force)
    output.check_outputs(output=out)
    if not (np.isfinite(waviness) and 0 < waviness < 10):
        raise InputError(f"--waviness: {waviness!r} must be in (0, 10)")
    if gd_n0 is not None:
        if not (np.isfinite(gd_n0) and gd_n0 >= 0):
            raise InputError(f"--gd-n0: {gd_n0!r} must be >= 0 m^3")
        sd = sf.iso_to_angular(gd_n0, waviness)
        what = f"Gd(n0) = {gd_n0:g} m^3"
    else:
        sd = sf.class_coefficient(surface_class, value, waviness,
                                  keys=("--class", "--class-value"))
        what = f"class {surface_class} ({value})"
    nyq = 0.5 / spacing if spacing > 0 else float("inf")
    lo, hi = _band(band, (0.0025, min(10.0, nyq)))
    x, z = sf.synthetic_profile(length, spacing, sd, sf.PowerLaw(waviness),
                                (2 * np.pi * lo, 2 * np.pi * hi), seed)
    with staged(out, "--output") as tmp:  # a failed write never leaves half a profile
        write_csv(tmp, x, z)
    output.info(f"{out}: {x.size} samples, {length:g} m at {spacing:g} m; {what}, "
                f"Sd(1 rad/m) = {sd:.4g} m^3, w = {waviness:g}, band {lo:g}-{hi:g} cycles/m, "
                f"seed {seed}")


def _decimals(x: float, digits: int = 4) -> int:
    """Decimals that give ``x`` ``digits`` significant digits (none for a large one)."""
    if not (math.isfinite(x) and x > 0):
        return digits - 1
    return max(0, digits - 1 - math.floor(math.log10(x)))


def register(app: typer.Typer) -> None:
    """Attach ``vbicheck surface ...`` to the main app."""
    app.add_typer(surface_app, name="surface")
