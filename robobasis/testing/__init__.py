"""robobasis.testing: the adapter contract suite.

Every robot adapter, built in or third-party, proves with one pytest suite that it honours
the behaviors' contract. In a test file:

    from robobasis.testing import AdapterContract

    class TestMyRobot(AdapterContract):
        @pytest.fixture
        def adapter(self):
            return MyRobotAdapter()

or, for an installed plugin: `robobasis contract NAME`, or `pytest -p
robobasis.testing.pytest_plugin --robobasis-adapter NAME -o python_files=suite.py
--pyargs robobasis.testing.suite`.
"""

from robobasis.core.framework.adapter_checks import registration_problems

from .contract import AdapterContract, ContractFailure

__all__ = ["AdapterContract", "ContractFailure", "registration_problems"]
