"""The Panda adapter passes the robobasis adapter contract."""

import pytest
from robobasis_panda import make_adapter

from robobasis.testing import AdapterContract


class TestPandaContract(AdapterContract):
    @pytest.fixture
    def adapter(self):  # type: ignore[no-untyped-def]
        return make_adapter()
