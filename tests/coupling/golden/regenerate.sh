#!/bin/sh
# Regenerates the golden files of tests/coupling/test_golden.cpp with the
# program in BUILD (default build/): run from the repository root.
#   dem_only.csv       final state of dem_only.toml (mélange only, bonds, a calving event)
#   glacier_events.csv event times of scenarios/glacier_seasonal.toml over two years
set -e
BUILD=${BUILD:-build}
dir=tests/coupling/golden
tmp=$(mktemp -d)
(cd "$dir" && "$OLDPWD/$BUILD/fjord" run dem_only.toml --out "$tmp/dem_only.h5" \
   --set "output.state_path=\"$tmp/dem_only.state.h5\"" >/dev/null)
/usr/bin/python3 "$dir/dump_state.py" "$tmp/dem_only.state.h5" > "$dir/dem_only.csv"
"$BUILD/fjord" run scenarios/glacier_seasonal.toml --out "$tmp/glacier.h5" --set run.end_time_s=63072000.0 >/dev/null
/usr/bin/python3 -c "import h5py,sys; [print(repr(float(t))) for t in h5py.File(sys.argv[1])['events/time_s'][:]]" \
  "$tmp/glacier.h5" > "$dir/glacier_events.csv"
rm -rf "$tmp"
