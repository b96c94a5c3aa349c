"""Writes the final element state of a fjord state file as CSV (the golden
file of the mélange-only regression test): id, x, y, vx, vy, omega."""
import sys

import h5py

with h5py.File(sys.argv[1], "r") as f:
    e = f["state/elements"]
    ids = e["id"][:] if "id" in e else range(len(e["x_m"]))
    cols = [e[n][:] for n in ("x_m", "y_m", "vx_m_s", "vy_m_s", "omega_rad_s")]
    print("id,x_m,y_m,vx_m_s,vy_m_s,omega_rad_s")
    for k, i in enumerate(ids):
        print(",".join([str(int(i))] + [repr(float(c[k])) for c in cols]))
