"""What the workflow computes from polars and formulas: predictions (:mod:`.predict`), their
tables (:mod:`.tables`), the derived-formula files (:mod:`.formulas`), the ε-verification
(:mod:`.verification`), the paper's printed formulas and claims (:mod:`.paper`, :mod:`.claims`),
LESP (:mod:`.theodorsen`), the URANS validation (:mod:`.validation`) and CFD convergence
(:mod:`.convergence`)."""
