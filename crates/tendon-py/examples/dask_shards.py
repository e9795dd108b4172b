"""Count the non-isomorphic tendon structures of a job split into shards on a dask cluster.

Each ``tendon.Shard`` is a small picklable work unit: ship it to a worker, call ``.run()``
there, and add the returned counts with ``tendon.merge_counts``. The same shards can be run by
any batch system (``tendon enumerate --dof N --tendons M --shard I/K --count --json`` and
``tendon merge``).

    python dask_shards.py 4 6 8      # n = 4 joints, m = 6 tendons, 8 shards
"""

import operator
import sys

import tendon


def count_on_cluster(client, n, m, shards):
    """Counts of n joints and m tendons, computed as `shards` parts on a dask client."""
    parts = tendon.Shard.split(n, m, shards)
    # `methodcaller` pickles by reference to the standard library, so worker processes need only
    # the installed `tendon` package (a function defined in this file would need it on their path).
    futures = client.map(operator.methodcaller("run"), parts)
    return tendon.merge_counts(client.gather(futures))


def main(n=3, m=5, shards=4, processes=True):
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=processes) as cluster:
        with Client(cluster) as client:
            return count_on_cluster(client, n, m, shards)


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:4]]
    print(main(*args))
