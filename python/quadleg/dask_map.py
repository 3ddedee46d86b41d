"""A map's chunks as Dask tasks: the FMU's bytes go to every worker once, each
chunk is one task with a key derived from what it computes, and a chunk lost with
its worker is simply run again elsewhere by the scheduler."""

import hashlib

from distributed import as_completed

from . import fmu_runner


def run(client, scenario, fmu_bytes, ranges, on_chunk):
    """The chunks' DataFrames by chunk number, computed on `client`'s workers."""
    sha = fmu_runner.sha256(fmu_bytes)
    token = hashlib.sha256(f"{sha} {ranges} {scenario!r}".encode()).hexdigest()[:16]
    fmu = client.scatter(fmu_bytes, broadcast=True)
    shared = client.scatter(scenario, broadcast=True)
    keys = [f"quadleg-map-{token}-{i}" for i in range(len(ranges))]
    number = {k: i for i, k in enumerate(keys)}
    futures = [client.submit(fmu_runner.run_chunk, sha, fmu, shared, a, b, key=k) for k, (a, b) in zip(keys, ranges)]
    frames = {}
    for future, frame in as_completed(futures, with_results=True):
        i = number[future.key]
        frames[i] = frame
        if on_chunk:
            on_chunk(i, frame)
    return frames
