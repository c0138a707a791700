"""The DEM fidelity study: its points and seeds, the errors against the reference point with
their noise floors, the Pareto front and the recommendation, and its report section."""
