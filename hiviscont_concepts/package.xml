<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hiviscont_concepts</name>
  <version>0.1.0</version>
  <description>Concept server: teach, classify, query and list concepts of a FALCON or Hi-Viscont concept memory.</description>
  <maintainer email="maintainers@hiviscont.org">Hi-Viscont maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>hiviscont_msgs</exec_depend>
  <exec_depend>hiviscont_perception</exec_depend>
  <exec_depend>hiviscont_tasks</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
