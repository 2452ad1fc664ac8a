// LeadInPath: the destination curve that merges from where the tool stands onto a path that
// starts elsewhere (lead_in_path.hpp; docs/navigation.md §4.1).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "surfctl/reference/lead_in_path.hpp"

namespace surfctl {
namespace {

const Eigen::Vector2d kFrom(-0.7857, 0.3854);

std::shared_ptr<const SurfacePath> ellipse() {
  return std::make_shared<EllipsePath>(Eigen::Vector2d(-1.3, 0.3), Eigen::Vector2d(0.3, 0.15), 0.4);
}

TEST(LeadInPath, StartsWhereTheToolIsAndIsThePathAfterTheMerge) {
  const auto path = ellipse();
  const LeadInPath lead(path, kFrom, 0.3);
  EXPECT_LE((lead.params(0.0) - kFrom).norm(), 1e-15);
  EXPECT_LE((lead.offset() - (kFrom - path->params(0.0))).norm(), 0.0);
  // At rest at u = 0 in u (the smoothstep's σ' = σ'' = 0) up to the path's own motion.
  EXPECT_LE((lead.derivative(0.0) - path->derivative(0.0)).norm(), 1e-15);
  EXPECT_LE((lead.secondDerivative(0.0) - path->secondDerivative(0.0)).norm(), 1e-15);
  for (int k = 0; k <= 100; ++k) {
    const double u = 0.3 + 0.7 * k / 100.0;
    EXPECT_EQ(lead.params(u), path->params(u)) << u;
    EXPECT_EQ(lead.derivative(u), path->derivative(u)) << u;
    EXPECT_EQ(lead.merged(u), 1.0);
  }
  // The destination's distance to the path's point shrinks monotonically to 0.
  double last = (lead.params(0.0) - path->params(0.0)).norm();
  for (int k = 1; k <= 300; ++k) {
    const double u = k / 1000.0;
    const double gap = (lead.params(u) - path->params(u)).norm();
    EXPECT_LE(gap, last + 1e-15) << u;
    last = gap;
  }
  EXPECT_EQ(last, 0.0);
  EXPECT_FALSE(lead.closed());
  EXPECT_NE(lead.describe().find("LeadInPath(from (-0.7857, 0.3854) onto EllipsePath"), std::string::npos)
      << lead.describe();
}

TEST(LeadInPath, DerivativesMatchFiniteDifferencesAndAreC2AtTheMerge) {
  const LeadInPath lead(ellipse(), kFrom, 0.25);
  const double h = 1e-6;
  for (int k = 1; k < 400; ++k) {
    // Not at the merge itself: the third derivative jumps there, so the central difference of
    // ds/du is off by O(h) (the continuity of d²s/du² is checked below).
    if (k == 100) continue;
    const double u = k / 400.0;
    const Eigen::Vector2d d1 = (lead.params(u + h) - lead.params(u - h)) / (2 * h);
    const Eigen::Vector2d d2 = (lead.derivative(u + h) - lead.derivative(u - h)) / (2 * h);
    EXPECT_LE((d1 - lead.derivative(u)).norm(), 1e-7 * std::max(1.0, d1.norm())) << u;
    EXPECT_LE((d2 - lead.secondDerivative(u)).norm(), 1e-6 * std::max(1.0, d2.norm())) << u;
  }
  // Across u = r: s, ds/du and d²s/du² continuous (the lifted q̈_d has no jump there).
  const double e = 1e-9;
  EXPECT_LE((lead.params(0.25 + e) - lead.params(0.25 - e)).norm(), 1e-8);
  EXPECT_LE((lead.derivative(0.25 + e) - lead.derivative(0.25 - e)).norm(), 1e-6);
  EXPECT_LE((lead.secondDerivative(0.25 + e) - lead.secondDerivative(0.25 - e)).norm(), 1e-4);
}

TEST(LeadInPath, DestinationPathIsThePathItselfWhenItStartsAtTheTool) {
  const auto path = ellipse();
  EXPECT_EQ(destinationPath(path, path->params(0.0), 0.3), path);
  const auto lead = destinationPath(path, kFrom, 0.3);
  ASSERT_NE(lead, path);
  ASSERT_NE(dynamic_cast<const LeadInPath*>(lead.get()), nullptr);
  EXPECT_LE((lead->params(0.0) - kFrom).norm(), 1e-15);
}

TEST(LeadInPath, RejectsBadInputs) {
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message([] { LeadInPath(nullptr, kFrom, 0.3); }), "LeadInPath: path is null");
  const std::string zero = message([] { LeadInPath(ellipse(), kFrom, 0.0); });
  EXPECT_NE(zero.find("merge_fraction = 0"), std::string::npos) << zero;
  EXPECT_NE(zero.find("expected a value in (0, 1]"), std::string::npos) << zero;
  EXPECT_NE(message([] { LeadInPath(ellipse(), kFrom, 1.5); }).find("merge_fraction = 1.5"), std::string::npos);
  EXPECT_NE(message([] { LeadInPath(ellipse(), Eigen::Vector2d(NAN, 0.0), 0.3); }).find("from = (nan, "),
            std::string::npos);
  EXPECT_NE(message([] { destinationPath(nullptr, kFrom, 0.3); }).find("path is null"), std::string::npos);
  const LeadInPath lead(ellipse(), kFrom, 0.3);
  EXPECT_THROW(lead.params(1.5), std::invalid_argument);
  EXPECT_THROW(lead.merged(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
