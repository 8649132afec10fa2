# URANS with OpenFOAM (issue 6): static and plunging cases and the CFD figures 9b, 10, 14, 15.
# Until CFD results are configured (cfd.enabled), these targets are left out of `all` and the
# start-up message says so.


def cfd_targets():
    if not config["cfd"]["enabled"]:
        return []
    raise ValueError(
        "config: cfd.enabled is true but the OpenFOAM rules are not available yet; "
        "set cfd.enabled: false"
    )
