<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>qsdc_ros</name>
  <version>0.5.0</version>
  <description>Quantum-secure distributed control (QSDC) of microgrids as a ROS 2 system: one node per DER with its quantum register, the plant, an eavesdropper, recorders (rosbag2 bags), /diagnostics, a live Foxglove view.</description>
  <maintainer email="maintainers@qsdc-ros.org">qsdc_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>qsdc_msgs</exec_depend>
  <exec_depend>domain_coordinator</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- qutip, mcap, mcap-ros2-support and foxglove-sdk have no rosdep keys: pip installs them (README) -->

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
