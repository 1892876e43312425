"""thor_twin: an ament_python ROS 2 package that is pip-installable too.

The library (``thor_twin``) imports no rclpy; the nodes live in ``nodes/`` and install as the
``thor_twin_nodes`` package so that they do not claim a generic top-level name. The configs
(``msg_configs/*.yaml``) install twice: as package data ``thor_twin/msg_configs`` (found by
``thor_twin.paths`` without a checkout or an ament index, e.g. after ``pip install .``) and in
``share/thor_twin/msg_configs`` for ROS 2 tools; the launch file goes to
``share/thor_twin/launch``. ``install_requires`` lists the runtime libraries that PyPI has
(requirements.txt pins them; rclpy and the message packages come from ROS 2 or the ros-jazzy
wheels and are only needed by the nodes).
"""
from glob import glob
from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "thor_twin"
NODES = ["pulse_generator", "dummy_solver", "instrumentation", "rating", "recorder"]
HERE = Path(__file__).resolve().parent


def runtime_requirements() -> list[str]:
    """requirements-ros.txt: requirements.txt without the ROS wheels and the build tools."""
    lines = (HERE / "requirements-ros.txt").read_text().splitlines()
    return [line.split("==")[0].strip() for line in lines if line.strip() and not line.startswith("#")]


setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=["thor_twin", "thor_twin.*"]) + ["thor_twin.msg_configs", "thor_twin_nodes"],
    package_dir={"thor_twin_nodes": "nodes", "thor_twin.msg_configs": "msg_configs"},
    package_data={"thor_twin": ["model/*.yaml", "model/*.toml"], "thor_twin.msg_configs": ["*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/msg_configs", sorted(glob("msg_configs/*.yaml"))),
        ("share/" + PACKAGE + "/launch", ["launch_scripts/lab.launch.py"]),
    ],
    install_requires=runtime_requirements(),
    zip_safe=False,
    maintainer="thor_twin engineers",
    maintainer_email="thor-twin@example.org",
    description="ROS 2 digital twin of an aerospace impact test lab with a numba THOR-50M model",
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        "console_scripts": ["thor-twin = thor_twin.cli:main"]
        + [f"{node} = thor_twin_nodes.{node}:main" for node in NODES],
    },
)
