<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pcl_simplex</name>
  <version>0.1.0</version>
  <description>Surface reconstruction from 3-D range data by an adaptive, deformable 2-simplex mesh
    (Delingette 1994), as a PCL plugin: pcl::SimplexMeshReconstruction and command-line tools.</description>
  <maintainer email="pcl-simplex@example.com">pcl_simplex developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>pkg-config</buildtool_depend>

  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <depend>libflann-dev</depend>
  <depend>liblz4-dev</depend>
  <depend>boost</depend>

  <test_depend>gtest</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
