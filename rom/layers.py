"""Which modules form which layer of ``rom`` (no imports: the workflow reads this at parse time).

``ENGINE_FILES``: the symbolic engine, whose source defines every derived result.  Their hash
keys the derivation cache (:mod:`rom.derive`) and they are the code input of the workflow's
derive job; changing any other module re-derives nothing.
"""

ENGINE_FILES = (
    "harmonics.py",
    "model.py",
    "lie.py",
    "scaling.py",
    "averaging.py",
    "periodic_orbit.py",
    "corrections.py",
    "derive.py",
    "layers.py",
)
