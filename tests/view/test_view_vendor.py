"""The vendored Leaflet is the pinned release from the npm registry: every vendored file has
the sha256 the manifest recorded when docs/scripts/vendor_leaflet.py took it from the
tarball whose integrity the registry publishes, and the manifest names the pinned version
and that integrity."""

import hashlib
import json
import re

from uavwpt.view.assets import SCRIPTS, STATIC, STYLES

VENDOR = STATIC / "vendor"
# the release and the npm tarball's integrity (`npm view leaflet@1.9.4 dist.integrity`)
PINNED = {
    "leaflet": (
        "1.9.4",
        "sha512-nxS1ynzJOmOlHp+iL3FyWqK89GtNL8U8rvlMOsQdTTssxZwCXh8N2N"
        "B3GDQOL+YR3XnWyZAxwQixURb+FA74PA==",
    )
}


def manifest() -> dict:
    return json.loads((VENDOR / "manifest.json").read_text())


def test_the_manifest_names_the_pinned_versions_and_their_tarballs():
    found = manifest()
    assert set(found) == set(PINNED)
    for name, (version, integrity) in PINNED.items():
        assert found[name]["version"] == version
        assert found[name]["integrity"] == integrity
        assert found[name]["tarball"] == f"{name}-{version}.tgz"


def test_every_vendored_file_is_the_one_taken_from_the_tarball():
    listed = {path: digest for lib in manifest().values() for path, digest in lib["files"].items()}
    on_disk = {
        str(p.relative_to(VENDOR))
        for p in VENDOR.rglob("*")
        if p.is_file() and p.name != "manifest.json"
    }
    assert on_disk == set(listed), "a vendored file not in the manifest, or one missing"
    for path, digest in listed.items():
        assert hashlib.sha256((VENDOR / path).read_bytes()).hexdigest() == digest, path


def test_the_files_say_their_version_and_carry_their_licence():
    version = PINNED["leaflet"][0]
    head = (VENDOR / "leaflet" / "leaflet.js").read_text()[:200]
    assert re.search(rf"Leaflet {re.escape(version)}\b", head)
    assert "BSD 2-Clause License" in (VENDOR / "leaflet" / "LICENSE").read_text()


def test_the_page_loads_the_vendored_files():
    assert "vendor/leaflet/leaflet.js" in SCRIPTS
    assert "vendor/leaflet/leaflet.css" in STYLES
