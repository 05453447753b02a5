"""The falsifier: search a design's uncertainty set for a run that breaks its certificate's bound.

Modules, in the order data flows through them: ``trials`` (the points of the set a search
runs: corners, random points, optimizer proposals), ``runs`` (one trial on a worker, to one
row), ``falsifier`` (the search on the campaigns' Dask execution and result store, resumable;
replay) and ``report`` (the worst run per joint and the bound's tightness).
"""
