"""The committed `openapi.yaml`, generated from the app."""

from __future__ import annotations

import yaml

from .app import create_app
from .settings import Settings


def openapi_yaml() -> str:
    app = create_app(Settings(redis_url=None))
    return yaml.safe_dump(app.openapi(), sort_keys=False, allow_unicode=True)
