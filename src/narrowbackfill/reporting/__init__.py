"""The report: the checks against the published values (and the DEM's claims on intervals),
the HTML report's tables and sentences, and the figures' shared style and layout check."""
