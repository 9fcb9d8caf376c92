"""Ways of reading the error estimate's companion runs, against the actual error of a refined run.

    python benchmarks/error_readings.py [ex2 t15 t25 t35 truck truck15 truck30]
    python benchmarks/error_readings.py ex1 ex2-20-30 ex2-span25 truck35 tsukuba vbi2d veqmon

For Example 2 (three speeds), the three-span bridge at 15, 25 and 35 m/s and the five-axle
truck at 25 m/s (and at 15 and 30 m/s when named: ``tests/test_estimates_cases.py``), every
DAF of every class is compared with
the refined run of the tests (``tests/refined.py``: half the step, twice the frequency
points, twelve modes more and knots for them: the actual error; ``error_sources.py``'s
``all``) and each reading of the companions is floored as the estimate is
(``vbicheck.limits.ERROR_FLOOR``). It prints, per
reading: how many DAFs lie above their estimate (and the largest actual / estimate), and
over the DAFs whose actual error exceeds the floor the median and 90th percentile of
estimate / actual and the share within 3x.

Readings (docs/method.md section 5, "Two ways of reading the companions already run"):

* ``reported``: the estimate the workflow reports (coarse companion + truncation + step);
* ``point modes+step``: the truncation and step parts alone (the difference of the peaks);
* ``envelope modes+step``: each part as the largest difference of the histories
  ``(det + kappa sigma) / static`` within one period of the first bridge mode around the
  run's peak;
* ``class fit modes+step`` (and times 1.5): per speed and effect, a part's signed DAF
  differences over the classes fitted as ``a + b sqrt(Sd)``; ``|a| + |b| sqrt(Sd)`` plus
  the fit's largest residual;
* the reported parts combined otherwise than by their sum (the coarse companion's part is
  the reported estimate less the truncation and step parts): ``largest part``,
  ``max(coarse, modes) + step`` and their ``root sum of squares``.

A study, not a test: under a minute on two cores. Units: every DAF and error is
dimensionless; time [s]; Sd [m^3].
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from error_sources import _variants  # noqa: E402
from test_estimates_cases import (  # noqa: E402
    _example_2,
    _library_case,
    _three_span_case,
    _truck_case,
)

from vbicheck.case import read_case  # noqa: E402
from vbicheck.core.amplification import Histories, _sigma, amplification  # noqa: E402
from vbicheck.workflow import ERROR_FLOOR, _crossings, case_model, run_case  # noqa: E402

CASES = {
    "ex2": lambda: read_case(ROOT / "examples" / "example-2-defaults.toml"),
    "t15": lambda: _three_span_case(15.0),
    "t25": lambda: _three_span_case(25.0),
    "t35": lambda: _three_span_case(35.0),
    "truck": _truck_case,
    # the truck at the speeds tests/test_estimates_cases.py adds (15 m/s: the half grid's
    # quadrature overstated 21x; 30 m/s: the end reaction at the floor)
    "truck15": lambda: dataclasses.replace(_truck_case(), speeds=(15.0,)),
    "truck30": lambda: dataclasses.replace(_truck_case(), speeds=(30.0,)),
}
#: what runs when no case is named
DEFAULT = list(CASES)


def _preset(preset: str, speeds: str, span: str):
    """A library vehicle on the paper's bridge at ``speeds`` [m/s] on a ``span`` [m]."""
    return lambda: _library_case(preset, speeds, span)


# the cases beside the tests (docs/method.md section 5, "Cases beside the tests"), run when
# named: python benchmarks/error_readings.py ex1 ex2-20-30 ex2-span25 truck35 tsukuba vbi2d veqmon
CASES.update({
    "ex1": lambda: read_case(ROOT / "examples" / "example-1-defaults.toml"),
    "ex2-20-30": _example_2("[20.0, 30.0]"),
    "ex2-span25": _example_2("[15.0, 25.0, 35.0]", "25.0"),
    "truck35": lambda: dataclasses.replace(_truck_case(), speeds=(35.0,)),
    "tsukuba": _preset("tsukuba-ob18t-halfcar", "[15.0, 30.0]", "30.0"),
    "vbi2d": _preset("vbi2d-e01-2a3", "[20.0, 30.0]", "40.0"),
    "veqmon": _preset("veqmon2d-3a3", "[25.0]", "50.0"),
})


def _tops(h: Histories, coefficient: float, kappa: float) -> np.ndarray:
    """(det + kappa sigma) / static of every effect row, sample by sample [-]."""
    return (h.det + kappa * _sigma(h.var, coefficient)) / h.static[:, None]


def _envelope(run: Histories, other: Histories, coefficient: float, kappa: float,
              peak: np.ndarray, window: float) -> np.ndarray:
    """Per effect: the largest |run - other| within ``window`` [s] of the run's peak sample
    ``peak`` (other interpolated onto the run's samples; for shears and reactions not
    where an interpolation interval holds a support event) [-]."""
    t_run, t_other = run.crossing.time, other.crossing.time
    a, b = _tops(run, coefficient, kappa), _tops(other, coefficient, kappa)
    j = np.clip(np.searchsorted(t_other, t_run) - 1, 0, t_other.size - 2)
    lo, hi = t_other[j], t_other[j + 1]
    events = np.concatenate([t_other[other.crossing.events], t_run[run.crossing.events]])
    across = np.zeros(t_run.size, dtype=bool)
    for te in events:
        across |= (te >= lo - 1e-12) & (te <= hi + 1e-12)
    out = np.zeros(a.shape[0])
    for r in range(a.shape[0]):
        diff = np.abs(a[r] - np.interp(t_run, t_other, b[r]))
        near = np.abs(t_run - t_run[peak[r]]) <= window
        if run.jumps["jump_rows"][r]:
            near &= ~across
        out[r] = diff[near].max() if np.any(near) else diff[peak[r]]
    return out


def study(case) -> dict[str, np.ndarray]:
    """One value per effect, class and speed of every column the readings need [-]."""
    model = case_model(case)
    ref = model.statics()
    result = run_case(case, max_refinements=0)
    res = result.resolution
    runs = _crossings(model, case, res, True, companions=True)
    fine = _variants(case, res)["all"]  # the refined run error_sources compares with
    # one period of the first mode about the peak: +- pi / omega_1 (frequencies in rad/s)
    window = np.pi / float(case.bridge.frequencies(1)[0])
    kappa = case.settings.peak_factor
    cols: dict[str, list] = {k: [] for k in (
        "daf", "actual", "reported", "point_modes", "point_step", "env_modes", "env_step",
        "d_fewer", "d_more", "d_step", "sd", "group")}
    for speed in case.speeds:
        cr = runs.base[speed]
        main = Histories(cr, ref)
        subset = Histories(dataclasses.replace(cr, variance=cr.variance_subset), ref)
        comp = {k: None if getattr(runs, k) is None else Histories(getattr(runs, k)[speed], ref)
                for k in ("modes", "more", "step")}
        refined = model.crossing(speed, fine)
        for s in case.surfaces:
            row = result.row(speed, s.label)
            actual = amplification(refined, ref, s.coefficient, kappa).effects
            peak = np.argmax(_tops(main, s.coefficient, kappa), axis=1)

            env = {kind: np.zeros(len(main.names)) if h is None else
                   _envelope(subset, h, s.coefficient, kappa, peak, window)
                   for kind, h in comp.items()}
            env_modes, env_step = np.maximum(env["modes"], env["more"]), env["step"]
            sub = subset.dafs(s.coefficient, kappa)
            dafs = {k: None if h is None else h.dafs(s.coefficient, kappa)
                    for k, h in comp.items()}
            for i, name in enumerate(main.names):
                e = row.effects[name]
                cols["daf"].append(e.daf)
                cols["actual"].append(abs(e.daf - actual[name].daf))
                cols["reported"].append(e.error)
                cols["point_modes"].append(e.error_modes or 0.0)
                cols["point_step"].append(e.error_step or 0.0)
                cols["env_modes"].append(env_modes[i])
                cols["env_step"].append(env_step[i])
                for kind, col in (("modes", "d_fewer"), ("more", "d_more"), ("step", "d_step")):
                    cols[col].append(0.0 if dafs[kind] is None else sub[name] - dafs[kind][name])
                cols["sd"].append(s.coefficient)
                cols["group"].append(f"{speed:g} {name}")
    return {k: np.array(v) for k, v in cols.items()}


def class_fit(d: dict[str, np.ndarray], col: str) -> np.ndarray:
    """Per speed and effect, the signed differences over the classes fitted as
    ``a + b sqrt(Sd)``: ``|a| + |b| sqrt(Sd)`` plus the largest residual [-]."""
    out = np.zeros_like(d[col])
    for g in np.unique(d["group"]):
        m = d["group"] == g
        x = np.sqrt(d["sd"][m])
        design = np.stack([np.ones_like(x), x], axis=1)
        (a, b), *_ = np.linalg.lstsq(design, d[col][m], rcond=None)
        resid = np.abs(d[col][m] - design @ np.array([a, b])).max()
        out[m] = abs(a) + abs(b) * x + resid
    return out


def line(label: str, d: dict[str, np.ndarray], estimate: np.ndarray) -> str:
    """One reading's figures (module docstring)."""
    floor = ERROR_FLOOR * d["daf"]
    est = np.maximum(estimate, floor)
    q = d["actual"] / est
    big = d["actual"] > floor
    over = est[big] / d["actual"][big]
    return (f"  {label:<26} above {int(np.sum(q > 1)):3d}/{q.size} (max {q.max():.2f});"
            f" estimate/actual median {np.median(over):.2f}, p90 {np.percentile(over, 90):.1f},"
            f" within 3x {np.mean(over <= 3):.0%}")


def main(names: list[str]) -> None:
    for name in names or DEFAULT:
        t0 = time.perf_counter()
        d = study(CASES[name]())
        fit = (np.maximum(class_fit(d, "d_fewer"), class_fit(d, "d_more"))
               + class_fit(d, "d_step"))
        print(f"{name}: {d['daf'].size} DAFs ({time.perf_counter() - t0:.0f} s)")
        print(line("reported", d, d["reported"]))
        print(line("point modes+step", d, d["point_modes"] + d["point_step"]))
        print(line("envelope modes+step", d, d["env_modes"] + d["env_step"]))
        print(line("class fit modes+step", d, fit))
        print(line("1.5 x class fit", d, 1.5 * fit))
        modes, step = d["point_modes"], d["point_step"]
        coarse = np.maximum(d["reported"] - modes - step, 0.0)
        print(line("largest part", d, np.maximum.reduce([coarse, modes, step])))
        print(line("max(coarse, modes) + step", d, np.maximum(coarse, modes) + step))
        print(line("root sum of squares", d, np.sqrt(coarse**2 + modes**2 + step**2)))


if __name__ == "__main__":
    main(sys.argv[1:])
