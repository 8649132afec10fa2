"""OpenFOAM coupling: NACA geometry, C-grid meshes, static and plunging URANS cases, running
them safely, and reading their force coefficients.  The only code that knows OpenFOAM's files."""
