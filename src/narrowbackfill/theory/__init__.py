"""The analytical core: the thin-layer method of the paper (analytic), the classic theories
(classic), the method registry, the parameter ranges, the studies behind Figures 9-14 and
Table 2, and the free-body diagrams' numbers. Numpy and scipy; no file I/O. A change here
reruns the analytical jobs (the workflow's SOLVER_SOURCES are this folder)."""
