"""Measured road profiles: file formats (:mod:`.io`) and the classification
summary (:mod:`.classify`) on top of the numerics in :mod:`vbicheck.core.profile`
and :mod:`vbicheck.core.iri`."""
