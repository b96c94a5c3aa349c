"""Opening a fjord result of a calving scenario, for the plot scripts.

Shared by plot_summer_calving.py and plot_spring_calving.py: on top of
fjord_result.open_result, checks that the file is complete and that its
scenario (the resolved TOML in /config) has a calving event.
"""
import tomllib

from fjord_result import ResultError, open_result  # noqa: F401 (ResultError: for the importers)


def open_calving_result(path, required, scenario):
    """Returns (open h5py.File, scenario dict, first calving event); raises ResultError."""
    f = open_result(path, required, f"a fjord result of {scenario}")
    try:
        if f["config"].attrs.get("complete", 0) != 1:
            raise ResultError(f"{path} is marked incomplete (/config complete = 0)")
        raw = f["config/scenario_toml"][()]
        cfg = tomllib.loads(raw.decode() if isinstance(raw, bytes) else str(raw))
        events = cfg.get("melange", {}).get("calving_events", [])
        if not events:
            raise ResultError(f"{path}: the scenario has no [[melange.calving_events]]")
    except Exception:
        f.close()
        raise
    return f, cfg, events[0]
