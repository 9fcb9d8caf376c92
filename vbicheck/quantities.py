"""The bridge quantities a code provision may depend on, and the names of load effects.

One frozen :class:`BridgeQuantities` carries everything a dynamic allowance can be
evaluated at (natural frequencies, spans, loaded lengths, number of axles, distance of
the section from an expansion joint). :data:`VARIABLES` is the one registry of the
variables a provision may name: their description, SI unit, the units a provision file
may state them in, the ``vbicheck codes daf`` option and sample values for tables. The
provision loader, the evaluation, the CLI and the report read it from here.

Load effects are named ``<kind>:<place>`` (:func:`parse_effect`): kinds ``deflection``,
``moment``, ``shear``, ``reaction``; places ``span-N`` (mid-span of span N; a moment
there is sagging), ``support-K`` (supports numbered 1..n+1 from the left end; a moment
there is hogging) and ``x=12.5`` (a section at 12.5 m from the left end).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from .errors import InputError

EFFECT_KINDS = ("deflection", "moment", "shear", "reaction")
PLACE_KINDS = ("span", "support", "x")


@dataclass(frozen=True)
class VariableSpec:
    """One variable a provision may depend on.

    Attributes
    ----------
    name : str
        Key used in provision files (``[variable] name``).
    description : str
        What it is, in words.
    si_unit : str
        The SI unit the library takes it in (``""`` for a pure number).
    units : Mapping[str, float]
        Units a provision file may state it in, each with its size in ``si_unit``.
    option : str
        The ``vbicheck codes daf`` option that gives it (``""`` for none).
    keyword : str
        The keyword argument of :meth:`Provision.daf` that gives it (``""`` for none).
    samples : tuple of float
        Values in ``si_unit`` for the table of ``vbicheck codes show``.
    """

    name: str
    description: str
    si_unit: str
    units: Mapping[str, float]
    option: str
    keyword: str
    samples: tuple[float, ...]


FT = 0.3048  # m per international foot (exact by definition)

VARIABLES: dict[str, VariableSpec] = {v.name: v for v in (
    VariableSpec("none", "no variable", "", MappingProxyType({"": 1.0, "-": 1.0}), "", "",
                 (0.0,)),
    VariableSpec("frequency", "natural frequency of the bridge", "Hz",
                 MappingProxyType({"Hz": 1.0}), "--frequency", "frequency",
                 (1.0, 1.5, 2.0, 3.0, 4.0, 4.5, 5.0, 6.0, 8.0, 10.0, 15.0)),
    VariableSpec("span", "span (loaded length) of the bridge", "m",
                 MappingProxyType({"m": 1.0, "ft": FT}), "--span", "span",
                 (3.0, 5.0, 10.0, 20.0, 30.0, 40.0, 60.0, 100.0)),
    VariableSpec("axles", "number of axles", "axles", MappingProxyType({"axles": 1.0}),
                 "--axles", "n_axles", (1, 2, 3, 4)),
    VariableSpec("joint_distance", "distance of the section from an expansion joint", "m",
                 MappingProxyType({"m": 1.0, "ft": FT}), "--distance", "joint_distance",
                 (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)),
)}


# --------------------------------------------------------------------------------------
# effect names


@dataclass(frozen=True)
class EffectName:
    """A parsed load-effect name ``<kind>:<place>``.

    Attributes
    ----------
    kind : str
        ``deflection`` | ``moment`` | ``shear`` | ``reaction``.
    place : str
        ``span`` | ``support`` | ``x``.
    index : int or None
        Span number N (``span-N``) or support number K (``support-K``), from 1.
    x : float or None
        Position of a user section from the left end [m] (``x=12.5``).
    """

    kind: str
    place: str
    index: int | None = None
    x: float | None = None

    def __str__(self) -> str:
        if self.place == "x":
            return f"{self.kind}:x={self.x:g}"
        return f"{self.kind}:{self.place}-{self.index}"

    @property
    def hogging(self) -> bool:
        """True for a moment over a support (hogging, negative moment)."""
        return self.kind == "moment" and self.place == "support"


_PLACE_RE = re.compile(r"^(?:(span|support)-([1-9][0-9]*)|x=([^\s]+))$")


def parse_effect(name: str) -> EffectName:
    """Parse ``<kind>:<place>`` (e.g. ``moment:support-2``, ``deflection:x=12.5``).

    Raises :class:`~vbicheck.errors.InputError` naming what is allowed.
    """
    allowed = ("use <kind>:<place> with kind one of " + ", ".join(EFFECT_KINDS)
               + " and place span-N, support-K or x=<metres>")
    if not isinstance(name, str) or name.count(":") != 1:
        raise InputError(f"load effect {name!r}: {allowed}")
    kind, place = name.split(":")
    if kind not in EFFECT_KINDS:
        raise InputError(f"load effect {name!r}: unknown kind {kind!r}; {allowed}")
    m = _PLACE_RE.match(place)
    if not m:
        raise InputError(f"load effect {name!r}: unknown place {place!r}; {allowed}")
    if m.group(3) is not None:
        try:
            x = float(m.group(3))
        except ValueError:
            raise InputError(f"load effect {name!r}: x must be a number of metres") from None
        if not (math.isfinite(x) and x >= 0):
            raise InputError(f"load effect {name!r}: x must be a finite position >= 0 m")
        return EffectName(kind, "x", x=x)
    return EffectName(kind, m.group(1), index=int(m.group(2)))


# --------------------------------------------------------------------------------------
# the quantities


def _positive(name: str, v: Any, unit: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v <= 0:
        raise InputError(f"{name} {v!r}: must be a positive finite number [{unit}]")
    return float(v)


def _whole(name: str, v: Any) -> int:
    if (isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v)
            or v != int(v) or v < 1):
        raise InputError(f"{name} {v!r}: must be a whole number >= 1")
    return int(v)


@dataclass(frozen=True)
class BridgeQuantities:
    """What a provision may be evaluated at, for one bridge and vehicle.

    Parameters
    ----------
    frequencies : tuple of float
        Natural frequencies of the bridge in increasing order, fundamental first [Hz]
        (may be empty when not known).
    spans : tuple of float
        Span lengths from the left end [m] (one for a simply supported bridge).
    loaded_lengths : Mapping[str, float]
        Loaded length per effect name [m], where the analysis knows it (e.g. the length
        of the influence line's loaded part); empty when not given.
    n_axles : int or None
        Number of axles of the vehicle [-].
    joint_distance : float or None
        Distance of the section from an expansion joint [m]; None when not given.
    axles_on_lines : Mapping[str, int]
        Per effect name, the most axles of the vehicle that fit at once on the loaded
        part of the effect's influence line [-] (``take = "axles-on-influence-line"``);
        empty when not given.
    hogging_sections : frozenset of str
        The user sections' moments (``moment:x=...``) computed in the hogging sense (their
        larger static extreme): a provision takes them by its negative-moment rule, that of
        the nearest interior support's moment.
    """

    frequencies: tuple[float, ...] = ()
    spans: tuple[float, ...] = ()
    loaded_lengths: Mapping[str, float] = field(default_factory=dict)
    n_axles: int | None = None
    joint_distance: float | None = None
    axles_on_lines: Mapping[str, int] = field(default_factory=dict)
    hogging_sections: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        freqs = tuple(_positive("bridge frequency", f, "Hz") for f in self.frequencies)
        if any(b < a for a, b in zip(freqs, freqs[1:], strict=False)):
            raise InputError(f"bridge frequencies {list(freqs)}: must be in increasing order")
        object.__setattr__(self, "frequencies", freqs)
        object.__setattr__(self, "spans", tuple(_positive("span", s, "m") for s in self.spans))
        lengths = {str(k): _positive(f"loaded length of {k}", v, "m")
                   for k, v in dict(self.loaded_lengths).items()}
        object.__setattr__(self, "loaded_lengths", MappingProxyType(lengths))
        if self.n_axles is not None and (isinstance(self.n_axles, bool)
                                         or not isinstance(self.n_axles, int | float)
                                         or self.n_axles != int(self.n_axles)
                                         or self.n_axles < 1):
            raise InputError(f"number of axles {self.n_axles!r}: must be a whole number >= 1")
        counts = {str(k): _whole(f"number of axles on the influence line of {k}", v)
                  for k, v in dict(self.axles_on_lines).items()}
        object.__setattr__(self, "axles_on_lines", MappingProxyType(counts))
        if self.joint_distance is not None:
            d = self.joint_distance
            if isinstance(d, bool) or not isinstance(d, int | float) or not (
                    math.isfinite(d) and d >= 0):
                raise InputError(f"distance from a joint {d!r}: must be a finite number >= 0 [m]")
            object.__setattr__(self, "joint_distance", float(d))

    @classmethod
    def simple_span(cls, f1_hz: float, span: float, n_axles: int | None = None
                    ) -> BridgeQuantities:
        """A simply supported bridge: fundamental frequency [Hz], span [m], axles [-]."""
        return cls(frequencies=(f1_hz,), spans=(span,), n_axles=n_axles)

    @property
    def supports(self) -> tuple[float, ...]:
        """Positions of the supports from the left end [m] (n + 1 for n spans)."""
        out = [0.0]
        for s in self.spans:
            out.append(out[-1] + s)
        return tuple(out) if self.spans else ()

    def frequency(self, mode: int = 1) -> float | None:
        """The ``mode``-th natural frequency [Hz], None when not known."""
        return self.frequencies[mode - 1] if len(self.frequencies) >= mode else None

    def span_at(self, effect: EffectName) -> int | None:
        """The span number (from 1) the effect's place lies in; None at a support."""
        if effect.place == "span":
            return effect.index
        if effect.place == "x" and self.spans:
            sup = self.supports
            for i in range(len(self.spans)):
                if sup[i] <= (effect.x or 0.0) <= sup[i + 1]:
                    return i + 1
        return None

    def adjacent_spans(self, support: int) -> tuple[float, ...]:
        """Lengths of the spans meeting at support ``support`` (1 or 2 of them) [m]."""
        n = len(self.spans)
        return tuple(self.spans[i - 1] for i in (support - 1, support) if 1 <= i <= n)

    def check_place(self, effect: EffectName) -> None:
        """Raise :class:`InputError` when the effect's place is not on this bridge."""
        n = len(self.spans)
        if effect.place == "span" and not (1 <= (effect.index or 0) <= n):
            raise InputError(f"load effect {effect}: the bridge has {n} span(s)")
        if effect.place == "support" and not (1 <= (effect.index or 0) <= n + 1):
            raise InputError(f"load effect {effect}: supports are numbered 1..{n + 1}")
        if effect.hogging and not 2 <= (effect.index or 0) <= n:
            raise InputError(f"load effect {effect}: a moment over a support is over an "
                             "interior one" + (f" (2..{n})" if n > 1 else
                                               "; a simply supported bridge has none"))
        if effect.place == "x" and n and not (0 <= (effect.x or 0.0) <= self.supports[-1]):
            raise InputError(f"load effect {effect}: x must lie on the bridge "
                             f"(0..{self.supports[-1]:g} m)")


__all__ = ["EFFECT_KINDS", "FT", "PLACE_KINDS", "VARIABLES", "BridgeQuantities", "EffectName",
           "VariableSpec", "parse_effect"]
