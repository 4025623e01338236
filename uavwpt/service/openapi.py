"""The committed `openapi.yaml`, generated from the app: the document of a service with API
keys (Bearer auth required); an open service serves the same without the auth."""

from __future__ import annotations

import yaml
from pydantic import SecretStr

from .app import create_app
from .settings import Settings

# only its presence shapes the document: the placeholder key is never served
PLACEHOLDER_KEYS = SecretStr("openapi=placeholder-key")


def openapi_yaml(with_keys: bool = True) -> str:
    """The OpenAPI document as YAML, of a service with API keys or of an open one."""
    settings = Settings(
        redis_url=None, api_keys=PLACEHOLDER_KEYS if with_keys else None, api_keys_file=None
    )
    return yaml.safe_dump(create_app(settings).openapi(), sort_keys=False, allow_unicode=True)
