"""A sweep spread over a Dask `distributed` cluster (python3-distributed): every point loads the case with its
overrides and runs it on a worker; the points come back as rows of one table. Beside the tool's own shards
(`wheelset sweep --shard K/N`, docs/sweeps.md), this is the way when the cluster is already Dask's.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/dask_sweep.py            # a LocalCluster
    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/dask_sweep.py tcp://scheduler:8786

The workers must import the same wheelset (the same build on a shared path, or installed on every node). A point
that fails is that point's row (its error message in the column "error"), never the end of the sweep.
"""

# %% The points: speed x lateral load, on the paper's cg-load case.
import itertools
import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CASE = os.path.join(ROOT, "cases", "haque1996", "cg_load.toml")


def points(speeds=(20.0, 25.0, 30.0, 35.0), lateral_forces=(0.0, 20000.0), end_time=2.0):
    return [{"simulation.speed": v, "loads.lateral_force": q, "simulation.end_time": end_time}
            for v, q in itertools.product(speeds, lateral_forces)]


# %% One point, as a worker runs it: plain values in, a flat dict out (what pickles cheaply).
def run_point(case_file, overrides):
    import wheelset

    row = dict(overrides)
    try:
        r = wheelset.run(case_file, overrides)
    except (wheelset.InputError, wheelset.IoError) as e:
        row.update(termination="error", error=str(e))
        return row
    s = r.summary
    row.update(termination=s["termination"], termination_time=s["termination_time"], max_abs_y=s["max_abs_y"],
               max_LV_left=s["max_LV"]["left"], max_LV_right=s["max_LV"]["right"],
               min_N_left=s["min_N"]["left"], min_N_right=s["min_N"]["right"],
               first_flange_contact=s["first_flange_contact"], error="")
    return row


# %% The sweep on a cluster: `address` of a running scheduler, or None for a LocalCluster of `workers` processes.
def sweep(case_file, pts, address=None, workers=2):
    from dask.distributed import Client, LocalCluster

    cluster = None if address else LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                dashboard_address=None)
    with Client(address or cluster) as client:
        futures = client.map(run_point, [case_file] * len(pts), pts, pure=False)
        rows = client.gather(futures)
    if cluster is not None:
        cluster.close()
    return rows


# %% Run it and print the table (a pandas DataFrame where pandas is installed).
if __name__ == "__main__":
    rows = sweep(CASE, points(), address=sys.argv[1] if len(sys.argv) > 1 else None)
    try:
        import pandas

        print(pandas.DataFrame(rows).to_string(index=False))
    except ImportError:
        for r in rows:
            print(r)
