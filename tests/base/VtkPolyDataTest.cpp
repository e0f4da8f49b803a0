#include "base/VtkPolyData.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/Error.hpp"
#include "tests/fixtures/TemporaryFolder.hpp"

using namespace flexdie;

// Reference: the values written, read back from the file's text; the piece header must declare
// the counts ParaView uses to read the arrays.
TEST(VtkPolyData, WritesPointsArraysAndAPolyline) {
  Eigen::Matrix2Xd x(2, 3);
  x << 0.0, 1.0, 2.5, 40.0, 40.5, 41.0;
  VtkPolyData vtk(x, VtkPolyData::Topology::Polyline);
  vtk.addScalar("thickness", Eigen::Vector3d(1.0, 0.9, 0.8));
  vtk.addVector("displacement", Eigen::Matrix2Xd::Ones(2, 3));
  const std::string path = (test::temporaryFolder("flexdie_vtk_test") / "polyline.vtp").string();
  vtk.write(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  EXPECT_NE(s.find("NumberOfPoints=\"3\" NumberOfVerts=\"0\" NumberOfLines=\"1\""),
            std::string::npos);
  EXPECT_NE(s.find("2.5 41 0\n"), std::string::npos);
  EXPECT_NE(s.find("Name=\"thickness\" NumberOfComponents=\"1\""), std::string::npos);
  EXPECT_NE(s.find("1 0.9 0.8 "), std::string::npos);
  EXPECT_NE(s.find("Name=\"displacement\" NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_NE(s.find("<Lines>"), std::string::npos);
  EXPECT_THROW(vtk.write("/nonexistent/folder/x.vtp"), UserError);
}
