"""ROS 2 launch file of the lab (for a full ROS 2 Jazzy install; this repository's own machines
have no ``launch`` package and use launch_scripts/run_lab.sh, which does the same):

    ros2 launch thor_twin lab.launch.py [test:=vdt_10g_40ms] [reference:=BAG] [lab:=true] [seed:=7]

Starts the five nodes, each as its own process with the installed parameter file
(share/thor_twin/msg_configs/nodes.yaml) and the launch arguments on top; the pulse generator
waits until the other four are ready (a node still loading its numba kernels says so), each node
exits by itself at the end of the test, and the launch ends with them. The first node that exits
non-zero stops the whole lab (a Shutdown event), as run_lab.sh does; the recorder then removes
its unfinished bag.

Arguments: ``test`` (a test of msg_configs/test_matrix.yaml, empty: its default_test),
``reference`` (a test bag the rating node rates the twin against, empty: injury criteria and
transport only), ``lab`` (the synthetic lab configuration of the model), ``seed`` (its nuisance
seed, -1: none).
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, LogInfo, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

PACKAGE = "thor_twin"
NODES = ("recorder", "rating", "instrumentation", "dummy_solver", "pulse_generator")
# launch argument: (default, description, value type, [(node, parameter), ...])
ARGUMENTS = {
    "test": ("", "test of msg_configs/test_matrix.yaml; empty: its default_test", str,
             [("pulse_generator", "test")]),
    "reference": ("", "test bag to rate the twin against; empty: injury criteria and transport only", str,
                  [("rating", "reference")]),
    "lab": ("false", "lab configuration of the model (synthetic 'physical lab')", bool,
            [("dummy_solver", "lab")]),
    "seed": ("-1", "seed of the lab configuration's nuisance draws; -1: none", int,
             [("dummy_solver", "seed")]),
}


def node_overrides(node: str) -> dict:
    """The parameters of ``node`` that launch arguments set, typed as the node declares them."""
    return {param: ParameterValue(LaunchConfiguration(arg), value_type=value_type)
            for arg, (_default, _desc, value_type, routes) in ARGUMENTS.items()
            for target, param in routes if target == node}


def on_exit(node: str):
    """Event handler body: a node that failed stops the lab."""
    def handler(event, _context):
        if event.returncode != 0:
            return [LogInfo(msg=f"thor_twin: {node} failed (exit {event.returncode}); stopping the lab"),
                    EmitEvent(event=Shutdown(reason=f"{node} failed (exit {event.returncode})"))]
        return []
    return handler


def generate_launch_description():
    params_file = os.path.join(get_package_share_directory(PACKAGE), "msg_configs", "nodes.yaml")
    actions = [DeclareLaunchArgument(name, default_value=default, description=desc)
               for name, (default, desc, _type, _routes) in ARGUMENTS.items()]
    for node in NODES:
        process = Node(package=PACKAGE, executable=node, name=node, output="screen",
                       parameters=[params_file, node_overrides(node)])
        actions += [process, RegisterEventHandler(OnProcessExit(target_action=process, on_exit=on_exit(node)))]
    return LaunchDescription(actions)
