"""The short paths of the amplification give what the full one gives, bit for bit.

The workflow prepares each crossing once for every class (``Histories``) and takes only
the DAFs of the companion runs of the error estimate, and the coarse companion's DLC
(``workflow._with_errors``). Reference: :func:`amplification` of each crossing on its
own, as the error estimate is defined (``workflow.daf_error``). Tolerance: none (equal
floats): the same operations on the same arrays.

What this covers: one ``Histories`` serving every class and peak factor as a fresh one per
class does, and its ``dafs``/``dlc`` giving the DAFs and DLC of its full ``amplification``
(which :func:`amplification` itself is). The numbers of that full path are validated
elsewhere (closed forms, the paper's values, the JSON baselines); ``_full_path`` restates the
estimate's rule (the two truncation parts added, ``_both`` tested on its own below, and
``daf_error``) to pin the workflow to it.
"""

from __future__ import annotations

import dataclasses

import pytest

from vbicheck.case import load_case
from vbicheck.core import vehicle as vm
from vbicheck.core.amplification import Histories, amplification
from vbicheck.workflow import (
    _both,
    _speed_histories,
    _with_errors,
    analyse,
    case_model,
    daf_error,
)


def _full_path(run, speed, ref, sd, kappa):
    """The analysis's Amplification with each effect's error (name -> (error, error_modes,
    error_step)) and the DLC errors, from amplification() of every crossing."""
    cr = run.base[speed]
    a = amplification(cr, ref, sd, kappa)
    coarse = amplification(run.coarse[speed], ref, sd, kappa)
    sub = amplification(dataclasses.replace(cr, variance=cr.variance_subset), ref, sd, kappa)
    parts = []
    for companion in (run.modes, run.more, run.step):
        other = None if companion is None else amplification(companion[speed], ref, sd, kappa)
        parts.append({} if other is None else {
            name: abs(e.daf - other.effects[name].daf) for name, e in sub.effects.items()})
    fewer, more, step = parts
    # the truncation part: the companions with modes fewer and modes more added
    modes = {name: fewer.get(name, 0.0) + more.get(name, 0.0) for name in {*fewer, *more}}
    errors = {name: (daf_error(e.daf, coarse.effects[name].daf, modes.get(name, 0.0),
                               step.get(name, 0.0)), modes.get(name), step.get(name))
              for name, e in a.effects.items()}
    return a, errors, [abs(x - y) for x, y in zip(a.dlc, coarse.dlc, strict=True)]


def _cases(examples_dir):
    three = load_case(examples_dir / "continuous" / "three-span-half-car.toml")
    three = dataclasses.replace(three, speeds=(25.0,))
    ex2 = load_case(examples_dir / "example-2-defaults.toml")
    ex2 = dataclasses.replace(ex2, speeds=(35.0,))
    forces = vm.moving_forces(vm.static_axle_loads(ex2.vehicle), ex2.vehicle.axle_offsets)
    # every effect of a continuous bridge (shears and reactions jump at the supports), a
    # half car on a simple span, and moving forces (no random part)
    return {"three-span": three, "example-2": ex2,
            "moving-force": dataclasses.replace(ex2, vehicle=forces)}


@pytest.mark.parametrize("name", ["three-span", "example-2", "moving-force"])
def test_the_companions_daf_only_path_gives_the_full_paths_errors(examples_dir, name):
    case = _cases(examples_dir)[name]
    ref = case_model(case).statics()
    run = analyse(case)
    (speed,) = case.speeds
    h = _speed_histories(run, speed, ref)
    compared = 0
    # two peak factors on the same histories: what is kept per class is kept per kappa too
    for kappa in (1.0, 2.0):
        for s in case.surfaces:
            a, err = _with_errors(h.base.amplification(s.coefficient, kappa), h,
                                  s.coefficient, kappa)
            full, errors, dlc = _full_path(run, speed, ref, s.coefficient, kappa)
            assert a.dlc == full.dlc and err["dlc"] == dlc
            assert a.daf == full.daf and a.daf_moment == full.daf_moment
            assert (err["daf"], err["daf_moment"]) == (errors["deflection:span-1"][0],
                                                       errors["moment:span-1"][0])
            for effect, e in a.effects.items():
                assert (e.error, e.error_modes, e.error_step) == errors[effect], effect
                assert dataclasses.replace(e, error=None, error_modes=None,
                                           error_step=None) == full.effects[effect], effect
                compared += 1
    assert compared >= 2 * len(case.surfaces) * 2


def test_one_histories_serves_every_class_as_amplification_does(examples_dir):
    # the DAFs kept per (Sd, kappa) are never served to another class or peak factor
    case = _cases(examples_dir)["three-span"]
    ref = case_model(case).statics()
    cr = analyse(case).base[25.0]
    h = Histories(cr, ref)
    for kappa in (1.0, 3.0):
        for s in case.surfaces:
            fresh = amplification(cr, ref, s.coefficient, kappa)
            assert h.amplification(s.coefficient, kappa) == fresh
            assert h.dafs(s.coefficient, kappa) == {n: e.daf for n, e in fresh.effects.items()}
            assert h.dlc(s.coefficient, kappa) == fresh.dlc


def test_the_truncation_parts_add_and_keep_a_part_that_is_not_a_number():
    """The truncation part is the sum of the companions' with modes fewer and more (a
    missing one counts 0); a companion DAF that is not a number must make the estimate nan
    (a check is then incomplete, compare._check), never fall back on the other companion."""
    import math

    assert _both({"a": 0.1, "b": 0.3}, {"a": 0.2}) == {"a": pytest.approx(0.3), "b": 0.3}
    assert _both({}, {}) == {}
    for pair in (({"a": 0.1}, {"a": math.nan}), ({"a": math.nan}, {"a": 0.1})):
        assert math.isnan(_both(*pair)["a"])
