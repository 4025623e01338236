"""The id of anything a request or a plan names (IoTDs, depots, hover points)."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

Id = int | Annotated[str, Field(max_length=200)]
