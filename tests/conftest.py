import os

from hypothesis import HealthCheck, settings

# CI gets more examples than a developer's quick run; both are deterministic.
settings.register_profile("ci", max_examples=300, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=100, derandomize=True)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

# A figure with a layout problem fails the tests (and every build they run); a user's build saves
# it and the report warns (narrowbackfill.reporting.plotting.save_figure).
os.environ["NARROWBACKFILL_STRICT_LAYOUT"] = "1"
