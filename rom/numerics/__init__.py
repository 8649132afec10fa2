"""Numbers: time integration of the full time-periodic ROM (:mod:`.simulate`) and numeric
evaluation of the engine's formulas (:mod:`.evaluate`)."""
