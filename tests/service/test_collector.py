"""The service's start is frozen out of the garbage collector's scans: a full collection
during a request walks what was made since, not every module, schema and kernel."""

import gc

from fastapi.testclient import TestClient

from uavwpt.service.app import create_app
from uavwpt.service.settings import Settings


def test_the_objects_of_the_start_are_frozen_and_a_full_collection_skips_them():
    gc.unfreeze()  # whatever an earlier app of this process froze
    app = create_app(Settings(redis_url=None, api_keys=None, api_keys_file=None))
    assert gc.get_freeze_count() == 0
    with TestClient(app) as client:
        frozen = gc.get_freeze_count()
        assert frozen > 10_000  # the modules, the app and its schemas
        assert client.get("/healthz").status_code == 200
        assert len(gc.get_objects(generation=2)) < frozen  # what a full collection walks
