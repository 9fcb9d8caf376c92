"""Slips of a provision file that msgspec's error form once mangled (review of b236566):
a ``form`` key outside a rule, a key holding msgspec's " - at `$" or a newline, and a
field name with a digit (``c0``) checked by a part's own ``__post_init__``."""

import math
import tomllib
from pathlib import Path

import msgspec
import pytest

from vbicheck.errors import ProvisionError
from vbicheck.provisions import get_provision, rules
from vbicheck.provisions.loading import parse_document


def _refused(pid, mutate) -> str:
    path = get_provision(pid).path
    doc = tomllib.loads(Path(path).read_text())
    mutate(doc)
    with pytest.raises(ProvisionError) as exc:
        parse_document(doc, Path(path))
    return str(exc.value)


@pytest.mark.parametrize("mutate, expected", [
    (lambda d: d["source"].update(form="constant", status="bad"),
     "source.status: 'bad': must be one of"),
    (lambda d: d["code"].update(form="piecewise"),
     "code.form: unknown key; allowed here: name, title"),
    (lambda d: d["code"].update({"a - at `$.x`": 1}), "code.a - at `$.x`: unknown key"),
    (lambda d: d["code"].update({"a\nb": 1}), ": unknown key; allowed here: name"),
    (lambda d: d.update(rule={"form": "logarithmic", "c0": math.inf, "c1": 0.1}),
     "rule.c0: inf: must be a finite number"),
])
def test_slip_names_its_field(mutate, expected):
    assert expected in _refused("sia160", mutate)


class _Probe(rules.Part, kw_only=True):
    v: rules.Finite
    w: tuple[rules.Finite, ...] = ()
    u: rules.Finite | None = None


@pytest.mark.parametrize("data, field", [
    ({"v": math.inf}, "v"), ({"v": 1.0, "w": [2.0, math.nan]}, "w"),
    ({"v": 1.0, "u": -math.inf}, "u")])
def test_every_finite_field_refuses_inf_and_nan(data, field):
    """Finite is found by its marker in the resolved hints (a single value, in a tuple, or
    optional), in any module, however the part is made."""
    with pytest.raises(msgspec.ValidationError, match=f"^{field}: .*must be a finite number"):
        rules.parse(data, _Probe)
    with pytest.raises(ValueError, match=f"^{field}: "):
        _Probe(**{k: tuple(x) if isinstance(x, list) else x for k, x in data.items()})
    assert rules.parse({"v": 1.0, "w": [2.0], "u": None}, _Probe).w == (2.0,)
