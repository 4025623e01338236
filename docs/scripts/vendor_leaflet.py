"""Vendor Leaflet into the operator's view: `npm pack` the pinned version from the npm
registry, check the tarball against the integrity the registry publishes for it, copy the
dist files the page loads and the licence into uavwpt/view/static/vendor/leaflet/, and write
the manifest (version, tarball integrity, sha256 of every vendored file) that
tests/view/test_vendor.py checks.

    python docs/scripts/vendor_leaflet.py            # the version pinned below
    python docs/scripts/vendor_leaflet.py 1.9.4

A new version: run it with the version, then update PINNED in tests/view/test_vendor.py to
the manifest's version and integrity (the test fails until both agree).
"""

from __future__ import annotations

import base64
import hashlib
import json
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

VERSION = "1.9.4"
FILES = {
    "package/dist/leaflet.js": "leaflet.js",
    "package/dist/leaflet.css": "leaflet.css",
    "package/LICENSE": "LICENSE",
}
VENDOR = Path(__file__).resolve().parents[2] / "uavwpt" / "view" / "static" / "vendor"


def npm(*args: str, cwd: Path | None = None) -> str:
    return subprocess.run(
        ["npm", *args], check=True, capture_output=True, text=True, cwd=cwd
    ).stdout.strip()


def main(version: str = VERSION) -> None:
    published = npm("view", f"leaflet@{version}", "dist.integrity")
    with tempfile.TemporaryDirectory() as tmp:
        name = npm("pack", f"leaflet@{version}", "--silent", cwd=Path(tmp)).splitlines()[-1]
        tarball = Path(tmp) / name
        digest = (
            "sha512-" + base64.b64encode(hashlib.sha512(tarball.read_bytes()).digest()).decode()
        )
        if digest != published:
            raise SystemExit(f"{name}: integrity {digest} is not the registry's {published}")
        out = VENDOR / "leaflet"
        out.mkdir(parents=True, exist_ok=True)
        files = {}
        with tarfile.open(tarball) as tar:
            for member, target in FILES.items():
                data = tar.extractfile(member).read()  # type: ignore[union-attr]
                (out / target).write_bytes(data)
                files[f"leaflet/{target}"] = hashlib.sha256(data).hexdigest()
    manifest = {
        "leaflet": {
            "version": version,
            "registry": "npm",
            "tarball": f"leaflet-{version}.tgz",
            "integrity": digest,
            "licence": "BSD-2-Clause",
            "files": files,
        }
    }
    (VENDOR / "manifest.json").write_text(json.dumps(manifest, indent=1) + "\n")
    print(f"vendored leaflet {version} ({digest[:20]}...) into {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
