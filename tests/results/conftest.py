"""A short quarter-truck run (leaf spring, 4 s) as RunResult, RunData and run directory, shared by the figure tests."""

import pytest


@pytest.fixture(scope="session")
def qt_result():
    from crane_model.studies.quarter_truck import QuarterTruckCase
    from crane_model.studies.quarter_truck_time import run_case

    return run_case(QuarterTruckCase("leaf-spring"), duration=4.0)


@pytest.fixture(scope="session")
def qt_run(qt_result):
    from crane_model.results.rundir import from_result

    return from_result(qt_result, name="qt", connections=["axle_1.top.force", "axle_2.top.force"])


@pytest.fixture(scope="session")
def qt_dir(qt_run, tmp_path_factory):
    from crane_model.results.rundir import save_run

    return save_run(qt_run, tmp_path_factory.mktemp("runs") / "qt")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
