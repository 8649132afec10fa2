"""The symbolic engine: the ROM of §4 as vector fields (:mod:`.model`), trigonometric series
(:mod:`.harmonics`), Lie brackets (:mod:`.lie`), the ε-scalings of §5 (:mod:`.scaling`), the
VOC series and averaging (:mod:`.averaging`), the periodic-orbit route (:mod:`.periodic_orbit`),
the cycle-mean corrections (:mod:`.corrections`) and the cached entry point (:mod:`.derive`).

Its source files key the derivation cache (``rom.layers.ENGINE_FILES``); nothing outside
``engine/`` changes a derived formula.
"""
