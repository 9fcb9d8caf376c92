"""A provision's allowance for one bridge and one named load effect.

:func:`evaluate` takes the provision's variable the way the code takes it for that
effect (its ``[[per_effect]]`` rules: e.g. AASHTO Standard Art. 3.8.2: the span for a
positive moment, the mean of the two adjacent spans for a negative moment; JTG D60
4.3.2: the first frequency for sagging moment and shear, the second for hogging moment),
or by default the fundamental frequency, the span the section lies in, the vehicle's
number of axles and the given distance from a joint. Two ways read the analysis of the
effect's exact influence line: ``loaded-length`` (the length of its loaded part) and
``axles-on-influence-line`` (the most axles of the vehicle on that part at once). It
never extrapolates: outside the valid range, or without a quantity it needs, the
allowance is *not applicable* with the reason.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..errors import NotApplicableError
from ..quantities import BridgeQuantities, EffectName, parse_effect
from .model import PerEffect, Provision, weakest

if TYPE_CHECKING:
    import numpy as np

_ORDINAL = {1: "1st", 2: "2nd", 3: "3rd"}


@dataclass(frozen=True)
class Allowance:
    """The code's allowance for one effect of one bridge.

    Attributes
    ----------
    value : float or None
        The code's DAF (1 + increment, or the factor) [-]; None when not applicable or
        included.
    verdict : str or None
        ``"not applicable"`` or ``"included"`` when ``value`` is None, else None.
    reason : str
        Why not applicable / included, or the note of a weaker-status range.
    status : str
        Confirmation status of the value for this bridge and effect.
    basis : str
        The quantity the value was evaluated at, e.g. ``"f0 = 3.2 Hz"``.
    covers : bool
        True when the provision covers the effect's kind (``Provision.covers``).
    note : str
        What a reader must know about applying it to this effect: an effect the
        provision does not cover, a local-effect provision on a global effect.
    x : float or None
        The provision's variable as taken for this effect, in the provision's unit
        (None for a provision without a variable, or when none could be taken).
    """

    value: float | None
    verdict: str | None
    reason: str
    status: str
    basis: str
    covers: bool = True
    note: str = ""
    x: float | None = None


def basis_text(p: Provision, si: float) -> str:
    """``"f0 = 3.2 Hz"``, ``"L = 98.43 ft (30 m)"``: the variable of ``p`` at ``si`` (its
    value in SI: Hz, m, axles), in the provision's unit."""
    x = si / p.variable.si_scale
    unit = "" if p.variable.unit == "axles" else f" {p.variable.unit}"
    text = f"{p.variable.symbol} = {x:.4g}{unit}"
    if p.variable.name == "span" and p.variable.unit != "m":
        text += f" ({si:g} m)"
    return text


def _ordinal(n: int) -> str:
    return _ORDINAL.get(n, f"{n}th")


def _rule_for(p: Provision, eff: EffectName, q: BridgeQuantities) -> PerEffect | None:
    end = eff.place == "support" and eff.index in (1, len(q.spans) + 1)
    return next((r for r in p.per_effect if r.matches(eff.kind, eff.place, end)), None)


def _rule_effect(eff: EffectName, q: BridgeQuantities) -> tuple[EffectName, str]:
    """The effect whose per-effect rule and span ``eff`` takes, and how (text): a section
    moment computed hogging (``q.hogging_sections``) is a negative moment, taken as the
    moment over the nearest interior support (AASHTO Standard 3.8.2.2: the mean of the
    adjacent spans for negative moment; JTG D60 4.3.2: f2 for hogging moment); any other
    effect is itself."""
    if str(eff) not in q.hogging_sections or len(q.spans) < 2:
        return eff, ""
    supports = q.supports[1:-1]  # the interior ones
    k = min(range(len(supports)), key=lambda i: abs(supports[i] - (eff.x or 0.0)))
    return (EffectName("moment", "support", index=k + 2),
            f"hogging, as the moment over support {k + 2}")


def _span_of(q: BridgeQuantities, eff: EffectName, take: str) -> tuple[float, str]:
    """The length [m] a span-based provision uses for ``eff``, and how it was taken."""
    if not q.spans:
        raise NotApplicableError("needs the span, which is not given")
    if take == "loaded-length":
        if str(eff) not in q.loaded_lengths:
            raise NotApplicableError(f"needs the loaded length of {eff}, which the analysis "
                                     "does not give")
        return q.loaded_lengths[str(eff)], f"loaded length of {eff}"
    n = q.span_at(eff)
    if n is not None:
        return q.spans[n - 1], f"span {n}" if len(q.spans) > 1 else ""
    adj = q.adjacent_spans(eff.index or 0)
    if take == "mean-adjacent-spans" and len(adj) == 2:
        return sum(adj) / 2, f"mean of spans {adj[0]:g} and {adj[1]:g} m"
    if len(adj) == 1 or adj[0] == adj[1]:
        return adj[0], "end span" if len(adj) == 1 and len(q.spans) > 1 else ""
    raise NotApplicableError(f"at support {eff.index} between spans of {adj[0]:g} and "
                             f"{adj[1]:g} m the provision does not say which length to take")


def _axles_on_line(p: Provision, q: BridgeQuantities, eff: EffectName) -> tuple[float, str]:
    """The most axles of the vehicle on the loaded part of ``eff``'s influence line [-]."""
    if str(eff) not in q.axles_on_lines:
        raise NotApplicableError(f"needs the number of axles {p.variable.symbol} on the "
                                 f"influence line of {eff}, which the analysis does not give")
    n = q.axles_on_lines[str(eff)]
    length = q.loaded_lengths.get(str(eff))
    where = f" ({length:.4g} m)" if length is not None else ""
    return float(n), f"axle{'s' if n != 1 else ''} on the influence line of {eff}{where}"


#: per-effect ``take`` values read from the analysis of the case (the influence line):
#: their rule's status applies to a single span too
FROM_ANALYSIS = ("loaded-length", "axles-on-influence-line")


def _variable(p: Provision, q: BridgeQuantities, eff: EffectName,
              rule: PerEffect | None) -> tuple[float, str]:
    """The variable [SI] for ``eff`` and how it was taken (text, may be empty)."""
    name = p.variable.name
    take = rule.take if rule is not None else ""
    if take == "none":
        raise NotApplicableError(rule.reason)
    if name == "frequency":
        mode = int(take.split("-")[1]) if take.startswith("mode-") else 1
        f = q.frequency(mode)
        if f is None:
            which = "fundamental frequency" if mode == 1 else \
                f"{_ordinal(mode)} natural frequency"
            raise NotApplicableError(f"needs the {which} of the bridge "
                                     f"{p.variable.symbol} [Hz], which is not given")
        return f, "" if mode == 1 else f"{_ordinal(mode)} natural frequency"
    if name == "span":
        return _span_of(q, eff, take)
    if name == "axles":
        if take == "axles-on-influence-line":
            return _axles_on_line(p, q, eff)
        if q.n_axles is None:
            raise NotApplicableError(f"needs the number of axles {p.variable.symbol}, which "
                                     "is not given")
        return float(q.n_axles), ""
    if name == "joint_distance":
        if q.joint_distance is None:
            raise NotApplicableError(
                f"needs the distance {p.variable.symbol} of the section from an expansion "
                "joint, which the case does not give")
        return q.joint_distance, ""
    raise AssertionError(name)  # pragma: no cover - the loader allows no other variable


def _note(p: Provision, eff: EffectName) -> str:
    notes = []
    if eff.kind not in p.effects:
        covered = ", ".join(p.effects) if p.effects else "no effect stated in its file"
        # (a load model that includes the amplification compares nothing)
        notes.append(f"{p.id} covers {covered}, not {eff.kind}"
                     + ("" if p.included else ": compared as asked"))
    if p.scope == "local":
        notes.append(f"{p.id} is for local effects ({p.local_effects}); {eff} is a global "
                     "effect of the span")
    return "; ".join(notes)


def evaluate(provision: Provision, quantities: BridgeQuantities, effect: str) -> Allowance:
    """The allowance of ``provision`` for load effect ``effect`` of a bridge.

    Parameters
    ----------
    provision : Provision
        The code provision.
    quantities : BridgeQuantities
        Frequencies [Hz], spans [m], loaded lengths [m], axles [-] (in all and per
        effect on its influence line) and distance from a joint [m] of the bridge and
        vehicle.
    effect : str
        Load-effect name ``<kind>:<place>`` (:func:`vbicheck.quantities.parse_effect`).

    Returns
    -------
    Allowance
        Its value (the code's DAF [-]) or why there is none, with status and basis.

    Raises :class:`~vbicheck.errors.InputError` for a malformed effect name or a place
    not on the bridge; a provision that does not apply is an Allowance, never an error.
    """
    p, q = provision, quantities
    eff = parse_effect(effect)
    if q.spans:
        q.check_place(eff)
    covers = eff.kind in p.effects
    note = _note(p, eff)
    if p.included:
        return Allowance(None, "included", "dynamic amplification is included in the "
                         f"characteristic values of {p.applies_to.load_model}; no separate "
                         "factor to compare", p.status, "", covers, note)
    if p.variable.name == "none":
        return Allowance(p.daf(), None, "", p.status, "", covers, note)
    as_eff, sense = _rule_effect(eff, q)
    rule = _rule_for(p, as_eff, q)
    try:
        # the analysis's quantities (loaded length, axles on the line) of the effect itself
        si, how = _variable(p, q, eff if rule is not None and rule.take in FROM_ANALYSIS
                            else as_eff, rule)
        how = "; ".join(t for t in (sense, how) if t)
    except NotApplicableError as exc:
        # a per-effect rule that rules the effect out carries its own status (an
        # unconfirmed "not evaluated here" is not a confirmed fact of the provision)
        status = p.status if rule is None else weakest(p.status, rule.status)
        return Allowance(None, "not applicable", str(exc), status, "", covers, note)
    x = si / p.variable.si_scale
    basis = basis_text(p, si)
    if how:
        basis += f", {how}"
    status = p.status_at(x)
    reason = ""
    if status != p.status:
        reason = next((r.note for r in p.status_ranges if r.contains(x)), "")
    # a single span takes the provision's own status; more spans, or spans not given
    # (`codes daf` without --span: the rule may be one for a continuous bridge), the rule's
    own = len(q.spans) != 1 or (rule is not None and rule.take in FROM_ANALYSIS)
    if rule is not None and own and weakest(status, rule.status) != status:
        status = weakest(status, rule.status)
        reason = "; ".join(t for t in (reason, f"per-effect rule {rule.status}: "
                                                 f"{rule.source}") if t)
    try:
        value = p.daf(**{p.variable.spec.keyword: int(si) if p.variable.name == "axles"
                         and si == int(si) else si})
    except NotApplicableError as exc:
        text = str(exc)
        if text.startswith(f"{p.id}: "):
            text = text[len(p.id) + 2:]
        return Allowance(None, "not applicable", text, status, basis, covers, note, x)
    return Allowance(value, None, reason, status, basis, covers, note, x)


def allowance_curve(provision: Provision, frequencies_hz: Sequence[float] | np.ndarray, *,
                    span: float | None = None, n_axles: int | None = None,
                    joint_distance: float | None = None) -> np.ndarray:
    """The provision's DAF at each fundamental frequency [Hz]; NaN where not applicable.

    Span [m], axles [-] and joint distance [m] are held fixed; a provision that needs one
    of them and does not get it, or includes the amplification in its load model, is NaN
    everywhere.
    """
    import numpy as np  # only the report's curves; `vbicheck codes ...` imports no numpy

    f = np.asarray(frequencies_hz, dtype=float)
    out = np.full(f.shape, np.nan)
    for i, fi in np.ndenumerate(f):
        try:
            out[i] = provision.daf(frequency=float(fi), span=span, n_axles=n_axles,
                                   joint_distance=joint_distance)
        except NotApplicableError:
            pass
    return out


__all__ = ["Allowance", "allowance_curve", "basis_text", "evaluate"]
