"""The interface every bridge model offers the coupled system: a modal beam on pinned supports.

The coupled system, the time grid, the settings and the amplification ask a bridge
only for what is defined here: natural frequencies, inverse modal masses, mode
shapes and their derivatives at any position, the support positions (where the
contact terms jump) and the exact static influence line of each named effect.
Nothing outside this package assumes sine modes, one span or mid-span.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import replace
from functools import cached_property

import numpy as np

from ...errors import InputError, PhysicsError
from .effects import Effect, InfluenceLines, LoadedPart, axles_on, default_effects, loaded_part


class ModalBridge(ABC):
    """A bridge as a sum of bending modes (implementations are frozen dataclasses).

    Subclasses define the attributes ``damping_ratio`` (one ratio or one per mode)
    and ``modes`` (a count or None) and the abstract methods below.
    """

    damping_ratio: float | tuple[float, ...]
    modes: int | None

    # ------------------------------------------------------------ geometry
    @property
    @abstractmethod
    def spans(self) -> tuple[float, ...]:
        """Span lengths, left to right. [m]"""

    @property
    @abstractmethod
    def rigidities(self) -> tuple[float, ...]:
        """Flexural rigidity EI of each span. [N m^2]"""

    @property
    @abstractmethod
    def masses(self) -> tuple[float, ...]:
        """Mass per unit length of each span. [kg/m]"""

    @property
    def n_spans(self) -> int:
        """Number of spans."""
        return len(self.spans)

    @property
    def supports(self) -> np.ndarray:
        """Support positions from the left end, 0 first. [m]"""
        return np.concatenate([[0.0], np.cumsum(self.spans)])

    @property
    def length(self) -> float:
        """Total length (the last support's position). [m]"""
        return float(np.sum(self.spans))

    def span_of(self, x: np.ndarray) -> np.ndarray:
        """Index (0-based) of the span each position ``x`` [m] lies in (supports to the right)."""
        return np.clip(
            np.searchsorted(self.supports, np.asarray(x, dtype=float), side="right") - 1,
            0,
            self.n_spans - 1,
        )

    # ------------------------------------------------------------ modes
    @abstractmethod
    def frequencies(self, modes: int) -> np.ndarray:
        """Circular natural frequencies of the first ``modes`` modes. [rad/s]"""

    @abstractmethod
    def modal_mass_inverse(self, modes: int) -> np.ndarray:
        """Inverse modal mass of each mode for the shapes of :meth:`derivatives`. [1/kg]"""

    @abstractmethod
    def derivatives(
        self, x: np.ndarray, modes: int, order: int, span: int | None = None
    ) -> np.ndarray:
        """``d^order phi_i / dx^order`` at positions ``x`` [m], shape ``x.shape + (modes,)``.

        Zero off the bridge. ``span`` picks the side at a support (curvature and
        shear may jump there); None means the span :meth:`span_of` gives.
        Units [phi], [phi/m], [phi/m^2], [phi/m^3].
        """

    def shapes(self, x: np.ndarray, modes: int) -> np.ndarray:
        """Mode shapes at ``x`` [m] (zero off the bridge), shape ``x.shape + (modes,)``."""
        return self.derivatives(x, modes, 0)

    def slopes(self, x: np.ndarray, modes: int) -> np.ndarray:
        """Mode slopes ``d phi / dx`` at ``x`` [m] (zero off the bridge). [phi/m]"""
        return self.derivatives(x, modes, 1)

    def wavenumbers(self, modes: int) -> np.ndarray:
        """Bending wavenumber of each mode, ``(omega^2 m / EI)^(1/4)``, the largest over
        the spans: the rate at which a mode's shape changes along the beam. [rad/m]"""
        w = self.frequencies(modes)
        ratio = max(m / ei for m, ei in zip(self.masses, self.rigidities, strict=True))
        return (w**2 * ratio) ** 0.25

    def damping_ratios(self, modes: int) -> np.ndarray:
        """Damping ratio of each of the first ``modes`` modes. [-]"""
        ratios = np.atleast_1d(np.asarray(self.damping_ratio, dtype=float))
        if ratios.size == 1:
            return np.full(modes, float(ratios[0]))
        if ratios.size < modes:
            raise PhysicsError(
                f"bridge.damping_ratio: {ratios.size} values given for {modes} modes"
            )
        return ratios[:modes]

    def default_modes(
        self,
        highest_frequency: float,
        *,
        factor: float = 2.5,
        minimum: int = 3,
        maximum: int = 60,
    ) -> int:
        """Number of modes: the first whose frequency reaches ``factor * highest_frequency``.

        ``highest_frequency`` is the highest circular frequency the loads bring
        into play (the vehicle's highest mode). [rad/s]
        """
        if self.modes is not None:
            return self.modes
        if isinstance(self.damping_ratio, tuple):
            return len(self.damping_ratio)
        w1 = float(self.frequencies(1)[0])
        target = factor * max(highest_frequency, w1)
        w = self.frequencies(min(maximum, self._modes_below(target)))
        n = int(np.searchsorted(w, target * (1.0 - 1e-12)) + 1)
        return int(min(max(n, minimum), maximum))

    def _modes_below(self, omega: float) -> int:
        """An upper bound of the number of modes up to and just above ``omega`` [rad/s]."""
        return 60

    # ------------------------------------------------------------ effects
    def effects(self, sections: Sequence[float] = ()) -> tuple[Effect, ...]:
        """The default effects plus those at user ``sections`` [m from the left end]."""
        from .effects import section_faults

        faults = section_faults(sections, self.spans)
        if faults:  # the first, in one line
            i, why = faults[0]
            raise InputError(f"analysis.sections[{i}]: {float(sections[i]):g}: {why}")
        return default_effects(self.spans, sections)

    @cached_property
    def _lines(self) -> InfluenceLines:
        return InfluenceLines(self.spans, self.rigidities)

    def influence(self, effect: Effect, x: np.ndarray) -> np.ndarray:
        """Exact static value of ``effect`` (in its design sense) per unit downward force
        at ``x`` [m]: m/N for a deflection, m for a moment, - for a shear or reaction."""
        return (effect.sense or 1.0) * self._lines.line(effect, x)

    def influences(self, effects: Sequence[Effect], x: np.ndarray) -> np.ndarray:
        """:meth:`influence` of several effects at once, shape ``x.shape + (len(effects),)``."""
        x = np.asarray(x, dtype=float)
        ms = self._lines.support_moments(x)
        out = np.empty(x.shape + (len(effects),))
        for i, e in enumerate(effects):
            out[..., i] = (e.sense or 1.0) * self._lines.line(e, x, ms)
        return out

    def coefficients(self, effect: Effect, modes: int) -> np.ndarray:
        """Value of ``effect`` (in its design sense) per unit modal coordinate, (modes,)."""
        x = np.array(effect.x)
        if effect.kind == "deflection":
            c = self.derivatives(x, modes, 0, effect.span)
        elif effect.kind == "moment":
            c = -self.rigidities[effect.span] * self.derivatives(x, modes, 2, effect.span)
        elif effect.kind == "shear":  # dM/dx = -EI w''' on the face, upward force
            c = -effect.side * self.rigidities[effect.span] * self.derivatives(
                x, modes, 3, effect.span
            )
        elif effect.kind == "reaction":
            k = effect.span
            c = np.zeros(modes)
            if k < self.n_spans:  # + dM/dx just right of the support
                c = c - self.rigidities[k] * self.derivatives(x, modes, 3, k)
            if k > 0:  # - dM/dx just left of it
                c = c + self.rigidities[k - 1] * self.derivatives(x, modes, 3, k - 1)
        else:  # pragma: no cover - Effect kinds are fixed
            raise ValueError(effect.kind)
        return (effect.sense or 1.0) * np.asarray(c, dtype=float)

    def kinks(self, effect: Effect) -> tuple[float, ...]:
        """Load positions [m] where the influence line of ``effect`` has a kink or a jump."""
        return (effect.x,)  # a shear line jumps there; its value is the limit from the face

    def loaded_part(self, effect: Effect, offsets: Sequence[float] | None = None) -> LoadedPart:
        """The loaded part of ``effect``'s exact static influence line (its design sense):
        the contiguous part of the governing sign that contains the line's extreme, and
        with the axle ``offsets`` [m] (behind the front axle) the most axles that fit on
        it at once (:func:`~vbicheck.core.bridge.effects.loaded_part`,
        :func:`~vbicheck.core.bridge.effects.axles_on`). Ends and length in [m]."""
        part = loaded_part(lambda x: self.influence(effect, x), self.length,
                           tuple(self.supports) + tuple(self.kinks(effect)))
        if offsets is None:
            return part
        return replace(part, axles=axles_on(offsets, part.length))

    def with_span(self, span: float) -> ModalBridge:
        """The same bridge with every span scaled so that the longest is ``span`` [m]
        (section, damping and mode count kept; a parametric study over span length)."""
        from .continuous import ContinuousBridge
        from .simple import Bridge

        factor = float(span) / max(self.spans)
        spans = tuple(s * factor for s in self.spans)
        if isinstance(self, Bridge):
            return replace(self, span=spans[0])
        if isinstance(self, ContinuousBridge):
            return replace(self, span_lengths=spans)
        raise TypeError(f"{type(self).__name__} does not scale")  # pragma: no cover

    def with_span_count(self, n: int) -> ModalBridge:
        """``n`` equal spans as long as this bridge's longest, with its section (one
        mass and EI for every span), damping and mode count (a study over the number
        of spans)."""
        from . import make_bridge

        n = int(n)
        if n < 1:
            raise InputError(f"number of spans {n!r}: must be at least 1")
        for name, values in (("mass_per_length", self.masses),
                             ("flexural_rigidity", self.rigidities)):
            if len(set(values)) > 1:
                raise InputError(f"bridge.{name}: one value per span; a study over the number "
                                 "of spans needs one value for the whole bridge")
        return make_bridge([max(self.spans)] * n, self.masses[0], self.rigidities[0],
                           self.damping_ratio, self.modes)

    def describe(self) -> str:
        """One line: the spans and supports."""
        if self.n_spans == 1:
            return f"simply supported, span {self.spans[0]:g} m"
        return (
            f"continuous over {self.n_spans} spans "
            f"({' + '.join(f'{s:g}' for s in self.spans)} m), pinned supports"
        )
