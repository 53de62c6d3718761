"""rcmodel: racing-wheelchair propulsion after Loiseau et al. (2022), reproduced and tested.

The folders are the layers of the data flow, imported downward only (ARCHITECTURE.md at the
repository root): ``inputs`` (athlete files, parameter sets) -> ``model`` (kinematics, strength,
resistance, cycle energy, long distance, sprint) -> ``studies`` (reproduction, calibration,
variants, sensitivity, validation) -> ``figures`` / ``report`` -> ``apps`` (cli, sweep, widgets),
with the shared ``errors``, ``io``, ``paper`` and ``chunks`` importable from every layer.
"""

__version__ = "0.1.0"
