<?xml version="1.0"?>
<package format="3">
  <name>fake_description</name>
  <version>0.1.0</version>
  <description>Test fixture of ccert: a package in a ROS workspace's src/</description>
  <maintainer email="ccert@example.org">ccert</maintainer>
  <license>Apache-2.0</license>
</package>
