<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>thor_twin</name>
  <version>0.1.0</version>
  <description>
    Digital twin of an aerospace / spaceflight impact test lab: sled pulses drive a numba model of
    the THOR-50M dummy, virtual instruments publish what the lab records, a rating node scores the
    twin against test data, everything is recorded to MCAP bags, and the sim-to-real gap is diagnosed.
  </description>
  <maintainer email="thor-twin@example.org">thor_twin engineers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS 2 packages the nodes and the launch file use (all in a Jazzy desktop install) -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <!-- Python libraries (requirements-ros.txt pins the tested versions for a pip install into a
       venv with system site packages; the -pip keys are rosdep's pip fallbacks for libraries
       that Ubuntu 24.04 does not package or packages too old: numba, rosbags, mcap, cma, SALib) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-imageio</exec_depend>
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-numba-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-cma-pip</exec_depend>
  <exec_depend>python3-salib-pip</exec_depend>
  <exec_depend>python3-imageio-ffmpeg-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
