"""A citable release: the version is narrowbackfill.__version__, and pyproject.toml, CITATION.cff,
CHANGELOG.md and the LICENSE agree with it."""

import re
import tomllib
from pathlib import Path

import yaml

import narrowbackfill

ROOT = Path(__file__).resolve().parents[1]


def test_pyproject_has_the_package_version():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["version"] == narrowbackfill.__version__
    assert project["scripts"]["narrowbackfill"] == "narrowbackfill.cli:main"


def test_citation_names_this_version_and_the_paper():
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert citation["cff-version"] == "1.2.0" and citation["type"] == "software"
    assert str(citation["version"]) == narrowbackfill.__version__
    assert citation["license"] == "MIT"
    (paper,) = citation["references"]
    assert paper["type"] == "article" and paper["doi"] == "10.1155/2019/1507825"


def test_changelog_has_an_entry_for_this_version_on_the_release_date():
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    headings = re.findall(r"^## \[(.+?)\] - (\d{4}-\d{2}-\d{2})$", (ROOT / "CHANGELOG.md").read_text(), re.MULTILINE)
    assert headings[0] == (narrowbackfill.__version__, str(citation["date-released"]))


def test_license_is_mit():
    assert (ROOT / "LICENSE").read_text().startswith("MIT License\n\nCopyright (c) 2026 the narrowbackfill authors")
