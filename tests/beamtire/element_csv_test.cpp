#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "beamtire/element_csv.h"

namespace bt::beamtire {
namespace {

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, c)) out.push_back(item);
  return out;
}

TEST(ElementCsv, RowsRoundTripTheState) {
  BeamTyreParams p;
  p.n_circ = 60;
  p.n_lat = 4;
  BeamTyre tyre(p);
  const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
  RimPose pose;
  pose.p_W = Eigen::Vector3d(0.1, 0.0, p.r_ref_m - 0.01);
  tyre.evaluate(pose, level, 0.0);
  std::string buf;
  append_element_rows(tyre, buf, 12, 0.012, false);
  const auto lines = split(buf, '\n');
  ASSERT_EQ(lines.size(), 240u);
  const auto header = split(element_csv_header(), ',');
  ASSERT_EQ(header.size(), 21u);
  int contact = 0;
  for (const std::string& line : lines) {
    const auto f = split(line, ',');
    ASSERT_EQ(f.size(), header.size()) << line;
    EXPECT_EQ(f[0], "12");
    EXPECT_EQ(std::stod(f[1]), 0.012);
    const int e = std::stoi(f[2]) * 4 + std::stoi(f[3]);
    const Eigen::Vector3d x = tyre.tip_W(e);
    // Fixed point, 9 decimals: within half a unit of the last digit.
    EXPECT_NEAR(std::stod(f[4]), x.x(), 5.01e-10);
    EXPECT_NEAR(std::stod(f[5]), x.y(), 5.01e-10);
    EXPECT_NEAR(std::stod(f[6]), x.z(), 5.01e-10);
    EXPECT_NEAR(std::stod(f[9]), tyre.u_m(Dir::r, e), 5.01e-10);
    EXPECT_NEAR(std::stod(f[12]), tyre.force_N(Dir::r, e), 5.01e-10);
    EXPECT_NEAR(std::stod(f[10]), tyre.force_N(Dir::theta, e), 5.01e-10);
    EXPECT_EQ(f[20], tyre.in_contact(e) ? "1" : "0");
    contact += tyre.in_contact(e);
  }
  EXPECT_EQ(contact, tyre.result().patch.n_contact);
  buf.clear();
  append_element_rows(tyre, buf, 12, 0.012, true);
  EXPECT_EQ(split(buf, '\n').size(), static_cast<std::size_t>(contact));
}

TEST(ElementCsv, FixedPointFormatting) {
  // A tyre with one element in contact gives known numbers; check the text itself.
  BeamTyreParams p;
  p.n_circ = 4;
  p.n_lat = 1;
  p.r_ref_m = 0.5;
  p.r_rim_m = 0.25;
  p.k.theta_lateral_Npm = 0.0;
  p.k.z_lateral_Npm = 0.0;
  p.k.r_axial_Npm = 1000.0;
  BeamTyre tyre(p);
  const contact::PlaneGround level(Eigen::Vector3d::UnitZ(), 0.0);
  RimPose pose;
  pose.p_W = Eigen::Vector3d(-1.25, 0.0, 0.4999);  // element 1 (bottom) 0.1 mm deep
  tyre.evaluate(pose, level, 0.0);
  std::string buf;
  append_element_rows(tyre, buf, 3, 0.25, true);
  // Ground force 0.1 N straight up at the ray point (x, 0, 0); pressure 0.1 N over
  // h_circ h_lat = (2 pi 0.5 / 4) m x 0.2 m.
  EXPECT_EQ(buf, "3,0.25,1,0,-1.25,0,0,0,0,-0.0001,0,0,-0.1,0,0,0.1,-1.25,0,0,0.636619772,1\n");
}

TEST(ElementCsv, ElementForcesSumToTheRimWrenchOnASlope) {
  // A 20 degree slope: the normal is far off the elements' rays, where the radial
  // multiplier alone would miss the load (N = -f_r / |n . e_r|).
  BeamTyreParams p;
  p.n_circ = 90;
  p.n_lat = 3;
  BeamTyre tyre(p);
  const double a = 20.0 * 3.14159265358979 / 180.0;
  const Eigen::Vector3d n(-std::sin(a), 0.0, std::cos(a));
  const contact::PlaneGround slope(n, 0.0);
  RimPose pose;
  pose.p_W = (p.r_ref_m - 0.012) * n + Eigen::Vector3d(0.0, 0.01, 0.0);
  tyre.evaluate(pose, slope, 0.0);
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  double N_sum = 0.0;
  for (int e = 0; e < tyre.size(); ++e) {
    BeamTyre::ElementOut o;
    tyre.element_out(e, o);
    F += o.F_W;
    M += (o.p_W - pose.p_W).cross(o.F_W);
    N_sum += o.pressure_Pa * p.h_circ_m() * p.h_lat_m();
    // Element-frame components are those of the world vector.
    EXPECT_NEAR(std::hypot(o.F[0], o.F[1], o.F[2]), o.F_W.norm(), 1e-12 * (1 + o.F_W.norm()));
  }
  const BeamResult& r = tyre.result();
  ASSERT_GT(r.patch.n_contact, 5);
  EXPECT_LT((F - r.F_W).norm(), 1e-12 * r.F_W.norm());
  EXPECT_LT((M - r.M_W).norm(), 1e-12 * (r.M_W.norm() + p.r_ref_m * r.F_W.norm()));
  // Frictionless: the load is the pressure integral, all along the slope normal.
  EXPECT_NEAR(N_sum, r.F_W.dot(n), 1e-9 * N_sum);
  EXPECT_LT((r.F_W - r.F_W.dot(n) * n).norm(), 1e-9 * r.F_W.norm());
}

}  // namespace
}  // namespace bt::beamtire
