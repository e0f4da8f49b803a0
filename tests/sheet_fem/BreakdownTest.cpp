// Bad input and numerical breakdown: UserError for bad parameters; NumericalBreakdown naming the
// element and the increment for a negative/zero Jacobian or thickness and for NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "SheetTestDriver.hpp"
#include "base/Error.hpp"

namespace flexdie {
namespace {

template <class F>
std::string breakdownMessage(F&& f) {
  try {
    f();
  } catch (const NumericalBreakdown& e) {
    return e.what();
  }
  return "no NumericalBreakdown";
}

TEST(SheetBreakdown, BadParametersAreUserErrors) {
  for (int which = 0; which < 4; ++which) {
    test::SheetScene scene = test::al1060Scene(FollowerPressureControl::PoleRise);
    if (which == 0) scene.sheet.thickness = 0;
    if (which == 1) scene.sheet.elements = 0;
    if (which == 2) scene.sheet.material.E = -1;
    if (which == 3) scene.sheet.thickness_points = 3;
    EXPECT_THROW(test::sheetModel(scene), UserError) << "case " << which;
  }
}

TEST(SheetBreakdown, NegativeJacobianNamesElementAndIncrement) {
  SheetBody body(test::al1060Scene(FollowerPressureControl::None, 10).sheet);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(body.dofCount());
  dq(3 * 1) = -8.0;  // node 1 (r = 5) pushed to r = -3: hoop radius of element 0 negative
  const std::string m = breakdownMessage([&] { body.advance(dq, 7); });
  EXPECT_NE(m.find("element 0"), std::string::npos) << m;
  EXPECT_NE(m.find("increment 7"), std::string::npos) << m;
  EXPECT_NE(m.find("Jacobian"), std::string::npos) << m;
}

TEST(SheetBreakdown, InvertedDirectorNamesElementAndIncrement) {
  SheetBody body(test::al1060Scene(FollowerPressureControl::None, 10).sheet);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(body.dofCount());
  dq(3 * 4 + 2) = dq(3 * 5 + 2) = 3.0;  // directors of nodes 4, 5 turned by 172 degrees
  const std::string m = breakdownMessage([&] { body.advance(dq, 12); });
  EXPECT_NE(m.find("element 4"), std::string::npos) << m;
  EXPECT_NE(m.find("increment 12"), std::string::npos) << m;
}

TEST(SheetBreakdown, VanishingThicknessNamesElementAndIncrement) {
  SheetBody body(test::al1060Scene(FollowerPressureControl::None, 10).sheet);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(body.dofCount());
  // A huge equibiaxial stretch of the outer elements: thickness -> exp(-eps) underflows.
  for (int i = 6; i <= 10; ++i) dq(3 * i) = 1e300 * (i - 5);
  const std::string m = breakdownMessage([&] { body.advance(dq, 3); });
  EXPECT_NE(m.find("increment 3"), std::string::npos) << m;
  EXPECT_NE(m.find("element"), std::string::npos) << m;
}

TEST(SheetBreakdown, NaNLoadIsReportedWithTheIncrement) {
  SheetModel model = test::sheetModel(test::al1060Scene(FollowerPressureControl::Pressure));
  IncrementLoad load;
  load.increment = 5;
  load.pressure_increment = std::nan("");
  const std::string m = breakdownMessage([&] {
    model.condense(load);
    model.recover(Eigen::VectorXd());
  });
  EXPECT_NE(m.find("NaN"), std::string::npos) << m;
  EXPECT_NE(m.find("increment 5"), std::string::npos) << m;
}

}  // namespace
}  // namespace flexdie
