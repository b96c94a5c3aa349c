"""Opens every group of a fjord result file with xarray (engine="h5netcdf")
and checks the netCDF-4 conventions io/netcdf.hpp promises: each group opens,
time is a dimension with coordinate values (plain float seconds, equal to
time_s), every variable has units and long_name, calendar = "365_day" where
model years appear, kind carries CF flags, snapshots have dimensions element
and bond.

    /usr/bin/python3 tests/io/open_with_xarray.py RESULT.h5 [--show] [--present]

Run by tests/io/test_netcdf.cpp on a file that holds every group (the
glacier and event groups with years), and with --present (only the groups
the file has; at least one; no years in a coupled file, whose time is the
DEM's) by tests/coupling/test_xarray.cpp on the results of real runs. Exit status 0: all checks pass;
1: a check failed (the message says which); 3: xarray or h5netcdf missing.
"""
import sys

try:
    import numpy as np
    import xarray as xr
    import h5netcdf  # noqa: F401  (the engine; imported to report its absence clearly)
except ImportError as e:
    print(f"missing Python package ({e}): install python3-xarray python3-h5netcdf "
          "(make deps installs them)", file=sys.stderr)
    sys.exit(3)

GROUPS = {  # group: (dimensions that must be there, the ones with coordinate values, years)
    "series": ({"time"}, {"time"}, False),
    "profiles": ({"time", "x"}, {"time", "x"}, False),
    "snapshots": ({"time"}, {"time"}, False),
    "snapshots/000000": ({"element", "bond", "bond_end", "xyz"}, set(), False),
    "glacier": ({"time"}, {"time"}, True),  # years in a glacier-only file (no /series), not in a coupled one
    "events": ({"time"}, {"time"}, True),
    "coupling": ({"time"}, {"time"}, False),
    "config": ({"line"}, set(), False),
}

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def check_variables(group, ds):
    for name, var in ds.variables.items():
        for attribute in ("units", "long_name"):
            check(attribute in var.attrs, f"/{group}/{name} has no {attribute}")


def check_time(group, ds, years):
    time = ds["time"]
    check(time.dtype == np.float64, f"/{group}/time decodes to {time.dtype}, not float seconds")
    check(time.attrs.get("units") == "s", f"/{group}/time units {time.attrs.get('units')!r}")
    check(np.array_equal(time.values, ds["time_s"].values), f"/{group}/time differs from time_s")
    check(ds["time_s"].dims == ("time",), f"/{group}/time_s is along {ds['time_s'].dims}, not time")
    calendar = time.attrs.get("calendar")
    check(calendar == ("365_day" if years else None), f"/{group}/time calendar {calendar!r}")


def check_group(path, group, show, coupled):
    dims, coords, years = GROUPS[group]
    years = years and not coupled
    with xr.open_dataset(path, group=group, engine="h5netcdf") as ds:
        if show:
            print(f"===== group={group!r}\n{ds}\n")
        check(dims <= set(ds.dims), f"/{group} has dimensions {sorted(ds.dims)}, expected {sorted(dims)}")
        for name in coords:
            check(name in ds.coords and ds[name].dims == (name,), f"/{group} has no coordinate {name}")
        check("time_s" not in ds.dims, f"/{group} has a dimension time_s besides time")
        check_variables(group, ds)
        if "time" in coords:
            check_time(group, ds, years)
        if group == "snapshots/000000":
            check_snapshot(ds)


def check_snapshot(snapshot):
    g = "/snapshots/000000"
    for name in ("x_m", "y_m", "vx_m_s", "radius_m", "kind", "id", "vertex_index"):
        check(snapshot[name].dims == ("element",), f"{g}/{name} is along {snapshot[name].dims}")
    check(snapshot["bonds"].dims == ("bond", "bond_end"), f"{g}/bonds is along {snapshot['bonds'].dims}")
    check(snapshot["bond_thickness_m"].dims == ("bond",), f"{g}/bond_thickness_m")
    check(snapshot["position_m"].dims == ("element", "xyz"), f"{g}/position_m is along {snapshot['position_m'].dims}")
    check(np.array_equal(snapshot["position_m"].values[:, 0], snapshot["x_m"].values), f"{g}/position_m x")
    kind = snapshot["kind"]
    check(list(kind.attrs.get("flag_values", [])) == [0, 1, 2, 3], f"{g}/kind flag_values {kind.attrs.get('flag_values')}")
    check(kind.attrs.get("flag_meanings") == "iceberg wall terminus calving", f"{g}/kind flag_meanings")
    check(snapshot["id"].dtype == np.uint64, f"{g}/id is {snapshot['id'].dtype}, not uint64")


def main():
    path = sys.argv[1]
    show = "--show" in sys.argv[2:]
    groups = list(GROUPS)
    coupled = False  # the file of test_netcdf.cpp holds every group, the glacier's with years
    if "--present" in sys.argv[2:]:
        import h5py
        with h5py.File(path, "r") as f:
            groups = [g for g in GROUPS if g in f]
            coupled = "series" in f and "glacier" in f
        check(len(groups) > 1, f"{path} holds none of the groups {sorted(GROUPS)} besides config")
    with xr.open_dataset(path, engine="h5netcdf") as root:  # the root: groups only, it must open
        if show:
            print(f"===== root\n{root}\n")
    for group in groups:
        try:
            check_group(path, group, show, coupled)
        except Exception as e:  # an open that fails is a failed check, with its message
            failures.append(f"/{group}: {type(e).__name__}: {e}")
    for message in failures:
        print("FAILED:", message, file=sys.stderr)
    print(f"{len(groups)} groups opened with xarray ({', '.join(groups)}), {len(failures)} failed checks")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
