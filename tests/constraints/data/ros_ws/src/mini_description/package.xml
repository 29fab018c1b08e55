<?xml version="1.0"?>
<package format="3">
  <name>mini_description</name>
  <version>0.1.0</version>
  <description>A three-joint arm laid out like franka_description (test fixture of ccert)</description>
  <maintainer email="ccert@example.org">ccert</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
</package>
