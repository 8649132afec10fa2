"""Figures only: each function draws tables or summaries computed elsewhere and returns a
matplotlib figure (:func:`.common.save` writes it): the theory's figures (:mod:`.theory`), the
URANS validation's (:mod:`.urans`) and the ε-verification's (:mod:`.verification`)."""

import matplotlib

matplotlib.use("Agg")  # no display needed (the workflow, CI and a headless cluster node)
