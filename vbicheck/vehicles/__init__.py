"""Vehicle models (one module each, see :mod:`.registry`) and the library of published
vehicles (:mod:`.library`)."""
