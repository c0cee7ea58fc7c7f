// Magnetometer filter [T; dT] in the paper's form (constant Q, x0 = 0, P0 = range^2, no
// dT walk, full updates): dense reference, gain and Phi, transitions, covariance health,
// |T| = B aid. The consistent model's additions are tested in test_consistency.cpp.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "magcone/estimator.hpp"
#include "magcone/mag_filter.hpp"
#include "magcone/motion.hpp"
#include "magcone/rng.hpp"
#include "magcone/sensors.hpp"

namespace magcone {
namespace {

using Mat36 = Eigen::Matrix<double, 3, state::kSize>;

MagFilterSettings paper_settings() {
  MagFilterSettings s;
  s.process_model = ProcessModel::kConstant;
  s.q_uT2 = 4.2e-6;
  s.hard_iron_walk_uT_sqrt_s = 0.0;
  s.observable_update = false;
  s.bounded_prior = false;
  return s;
}

// The textbook filter, everything 6x6 and dense, as a reference for the block-structured one.
// Templated on the scalar so it can also run in long double.
template <class Scalar>
struct DenseKalman {
  using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
  using Mat6 = Eigen::Matrix<Scalar, 6, 6>;
  using Mat3s = Eigen::Matrix<Scalar, 3, 3>;
  Scalar q_uT2, r_uT;
  Vec6 x = Vec6::Zero();
  Mat6 P;
  Eigen::Matrix<Scalar, 3, 6> H;

  DenseKalman(double q, double r, double p0_range) : q_uT2(q), r_uT(r) {
    P = Mat6::Identity() * Scalar(p0_range) * Scalar(p0_range);
    H << Mat3s::Identity(), Mat3s::Identity();
  }

  void predict(const Mat3& A) {
    Mat6 Phi = Mat6::Identity();
    Phi.template topLeftCorner<3, 3>() = A.cast<Scalar>();
    Eigen::Matrix<Scalar, 6, 3> Gamma;
    Gamma << Mat3s::Identity(), Mat3s::Zero();
    x = Phi * x;
    P = Phi * P * Phi.transpose() + Gamma * (q_uT2 * Mat3s::Identity()) * Gamma.transpose();
  }

  void update(const Vec3& y_uT) {
    const Mat3s R = r_uT * r_uT * Mat3s::Identity();
    const Mat3s S = H * P * H.transpose() + R;
    const Eigen::Matrix<Scalar, 6, 3> K = P * H.transpose() * S.inverse();
    x = x + K * (y_uT.cast<Scalar>() - H * x);
    const Mat6 I_KH = Mat6::Identity() - K * H;
    P = I_KH * P * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  }

  StateVec x_double() const { return x.template cast<double>(); }
  StateMat P_double() const { return P.template cast<double>(); }
};

struct ReferenceErrors {
  double worst_x = 0.0, worst_P = 0.0;              // over the whole run
  double worst_x_late = 0.0, worst_P_late = 0.0;    // after the first 20 steps
  double hard_iron_error_uT = 0.0;
};

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

Vec3 field_nav_uT(double inclination_deg = 66.0) { return field_nav_from_angles(50.0, rad(inclination_deg), rad(4.0)); }

// Random gyro steps (1.5 rad/s per axis) with readings of a consistent truth, updates on 3/4 of the steps.
template <class Scalar>
ReferenceErrors compare_with_dense(Propagation form, double p0_range_uT) {
  MagFilterSettings s = paper_settings();
  s.propagation = form;
  s.q_uT2 = 2e-4;
  s.r_uT = 0.3;
  s.p0_range_uT = p0_range_uT;
  MagFilter filter(s, 50.0);
  DenseKalman<Scalar> ref(s.q_uT2, s.r_uT, s.p0_range_uT);
  Rng rng(401);
  Vec3 T_true_uT = Vec3(20.0, -5.0, 45.0);
  const Vec3 hard_iron_uT = Vec3(15.0, -10.0, 25.0);
  const double dt_s = 0.01;
  ReferenceErrors e;
  for (int i = 0; i < 400; ++i) {
    const Vec3 gyro_body_rad_s = rng.normal3(1.5);
    const Mat3 A = body_vector_transition(gyro_body_rad_s, dt_s, form);
    T_true_uT = rotation_from_rotvec(-gyro_body_rad_s * dt_s) * T_true_uT;
    filter.predict(A, gyro_body_rad_s, dt_s);
    ref.predict(A);
    if (rng.uniform() < 0.75) {
      const Vec3 mag_body_uT = T_true_uT + hard_iron_uT + rng.normal3(0.3);
      filter.update(mag_body_uT);
      ref.update(mag_body_uT);
    }
    const double ex = ref.x_double().norm() > 0.0 ? rel(filter.x(), ref.x_double()) : filter.x().norm();
    const double eP = rel(filter.P(), ref.P_double());
    e.worst_x = std::max(e.worst_x, ex);
    e.worst_P = std::max(e.worst_P, eP);
    if (i >= 20) {
      e.worst_x_late = std::max(e.worst_x_late, ex);
      e.worst_P_late = std::max(e.worst_P_late, eP);
    }
  }
  e.hard_iron_error_uT = (filter.hard_iron_body_uT() - hard_iron_uT).norm();
  return e;
}

TEST(MagFilter, BlockFilterEqualsDenseReference) {
  // A prior of 60 uT keeps the problem well conditioned, so a double dense Joseph-form
  // filter is an exact-enough reference for the algebra.
  for (Propagation form : {Propagation::kExact, Propagation::kFirstOrder}) {
    const ReferenceErrors e = compare_with_dense<double>(form, 60.0);
    EXPECT_LT(e.worst_x, 1e-9) << static_cast<int>(form);
    EXPECT_LT(e.worst_P, 1e-9) << static_cast<int>(form);
    EXPECT_LT(e.hard_iron_error_uT, 1.5);  // it estimated something: not two zeros compared
  }
}

// The soft iron considered (soft_iron_consider): a dense 15-state filter over [T; dT; vec S]
// whose gain rows for S are zeroed (Schmidt), P in Joseph form for that gain, is the reference
// for the block filter's P and its cross-covariance C with S. Its R leaves out the part of
// the filter's s^2 max(B^2, |T|^2) that H_s P_ss H_s^T = s^2 |T|^2 already holds.
TEST(MagFilter, ConsideredSoftIronEqualsDenseSchmidtReference) {
  using Vec15 = Eigen::Matrix<double, 15, 1>;
  using Mat15 = Eigen::Matrix<double, 15, 15>;
  MagFilterSettings s = paper_settings();
  s.q_uT2 = 2e-4;
  s.r_uT = 0.3;
  s.p0_range_uT = 60.0;
  s.soft_iron_sigma = 0.03;
  s.soft_iron_consider = true;
  const double B_uT = 50.0, s2 = s.soft_iron_sigma * s.soft_iron_sigma;
  MagFilter filter(s, B_uT);
  Vec15 x = Vec15::Zero();
  Mat15 P = Mat15::Zero();
  P.topLeftCorner<6, 6>() = StateMat::Identity() * (s.p0_range_uT * s.p0_range_uT);
  P.bottomRightCorner<9, 9>() = Eigen::Matrix<double, 9, 9>::Identity() * s2;
  Mat3 W = Mat3::Identity();
  W << 1.03, 0.02, -0.01, 0.01, 0.97, 0.015, -0.02, 0.01, 1.01;
  Rng rng(409);
  Vec3 T_true_uT = Vec3(20.0, -5.0, 45.0);
  const Vec3 hard_iron_uT = Vec3(15.0, -10.0, 25.0);
  double worst_x = 0.0, worst_P = 0.0, worst_C = 0.0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 gyro_body_rad_s = rng.normal3(1.5);
    const Mat3 A = body_vector_transition(gyro_body_rad_s, 0.01, Propagation::kExact);
    T_true_uT = rotation_from_rotvec(-gyro_body_rad_s * 0.01) * T_true_uT;
    filter.predict(A, gyro_body_rad_s, 0.01);
    Mat15 Phi = Mat15::Identity();
    Phi.topLeftCorner<3, 3>() = A;
    x = Phi * x;
    P = Phi * P * Phi.transpose();
    P.topLeftCorner<3, 3>() += s.q_uT2 * Mat3::Identity();
    if (rng.uniform() < 0.75) {
      const Vec3 y = W * T_true_uT + hard_iron_uT + rng.normal3(0.3);
      filter.update(y);
      const Vec3 T = x.head<3>();
      Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
      H.leftCols<3>().setIdentity();
      H.middleCols<3>(3).setIdentity();
      for (int r = 0; r < 3; ++r) H.block<1, 3>(r, 6 + 3 * r) = T.transpose();
      const Mat3 R = Mat3::Identity() * (s.r_uT * s.r_uT + s2 * (std::max(B_uT * B_uT, T.squaredNorm()) - T.squaredNorm()));
      const Mat3 S = H * P * H.transpose() + R;
      Eigen::Matrix<double, 15, 3> K = P * H.transpose() * S.inverse();
      K.bottomRows<9>().setZero();
      x += K * (y - H.leftCols<6>() * x.head<6>());
      const Mat15 IKH = Mat15::Identity() - K * H;
      P = IKH * P * IKH.transpose() + K * R * K.transpose();
    }
    worst_x = std::max(worst_x, rel(filter.x(), x.head<6>()));
    worst_P = std::max(worst_P, rel(filter.P(), P.topLeftCorner<6, 6>()));
    const Eigen::MatrixXd C = P.topRightCorner<6, 9>();
    if (C.norm() > 0.0) worst_C = std::max(worst_C, rel(filter.soft_iron_cross_cov(), C));
  }
  EXPECT_LT(worst_x, 1e-9);
  EXPECT_LT(worst_P, 1e-9);
  EXPECT_LT(worst_C, 1e-9);
  EXPECT_GT(filter.soft_iron_cross_cov().norm(), 1e-3);  // it carried something: not two zeros compared
  EXPECT_LT((filter.hard_iron_body_uT() - hard_iron_uT).norm(), 3.0);
}

// The soft iron learnt (soft_iron_estimate): a dense EKF over z = [T_m; dT; vec S] with
// T_m' = W A W^-1 T_m (W = E + S), its transition Jacobian taken by central differences, and
// the reading y = T_m + dT (H = [E E 0]); S's gain rows zero until every 3-sigma of T and dT is
// within soft_iron_learn_after_uT. It checks the block filter's x, P, C = P_zs, P_ss and S,
// and that the learnt S is the device's (off the diagonal: the diagonal's common part trades
// with |T|, which no reading pins without the aid).
TEST(MagFilter, LearntSoftIronEqualsDenseEkfReference) {
  using Vec15 = Eigen::Matrix<double, 15, 1>;
  using Mat15 = Eigen::Matrix<double, 15, 15>;
  MagFilterSettings s = paper_settings();
  s.q_uT2 = 2e-4;
  s.r_uT = 0.3;
  s.p0_range_uT = 60.0;
  s.soft_iron_sigma = 0.03;
  s.soft_iron_estimate = true;
  s.soft_iron_learn_after_uT = 6.0;
  MagFilter filter(s, 50.0);
  Vec15 z = Vec15::Zero();
  Mat15 P = Mat15::Zero();
  P.topLeftCorner<6, 6>() = StateMat::Identity() * (s.p0_range_uT * s.p0_range_uT);
  // A symmetric S: S_ij and S_ji one entry of variance s^2.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      P(6 + 3 * i + j, 6 + 3 * i + j) = s.soft_iron_sigma * s.soft_iron_sigma;
      P(6 + 3 * i + j, 6 + 3 * j + i) = s.soft_iron_sigma * s.soft_iron_sigma;
    }
  Mat3 W_true;
  W_true << 1.03, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01;
  auto W_of = [](const Vec15& v) {
    Mat3 W;
    W << v(6), v(7), v(8), v(9), v(10), v(11), v(12), v(13), v(14);
    return Mat3(W + Mat3::Identity());
  };
  auto f = [&](const Vec15& v, const Mat3& A) {
    Vec15 out = v;
    const Mat3 W = W_of(v);
    out.head<3>() = W * A * W.inverse() * v.head<3>();
    return out;
  };
  Rng rng(411);
  Vec3 T_true_uT = Vec3(20.0, -5.0, 45.0);
  const Vec3 hard_iron_uT = Vec3(15.0, -10.0, 25.0);
  double worst_x = 0.0, worst_P = 0.0, worst_C = 0.0, worst_ss = 0.0, worst_s = 0.0;
  bool learning = false, learnt_at_some_point = false;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 gyro_body_rad_s = rng.normal3(1.5);
    const Mat3 A = body_vector_transition(gyro_body_rad_s, 0.01, Propagation::kExact);
    T_true_uT = rotation_from_rotvec(-gyro_body_rad_s * 0.01) * T_true_uT;
    filter.predict(A, gyro_body_rad_s, 0.01);
    Mat15 F;
    for (int j = 0; j < 15; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(z(j)));
      Vec15 a = z, b = z;
      a(j) += h;
      b(j) -= h;
      F.col(j) = (f(a, A) - f(b, A)) / (2.0 * h);
    }
    z = f(z, A);
    P = F * P * F.transpose();
    const Mat3 W = W_of(z);
    P.topLeftCorner<3, 3>() += W * (s.q_uT2 * Mat3::Identity()) * W.transpose();
    if (rng.uniform() < 0.75) {
      const Vec3 y = W_true * T_true_uT + hard_iron_uT + rng.normal3(0.3);
      const bool first = !filter.first_update_done();
      filter.update(y);
      if (!first && !learning) learning = P.topLeftCorner<6, 6>().diagonal().maxCoeff() <= 4.0;  // (6 / 3)^2
      Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
      H.leftCols<3>().setIdentity();
      H.middleCols<3>(3).setIdentity();
      const Mat3 R = Mat3::Identity() * (s.r_uT * s.r_uT);
      const Mat3 S = H * P * H.transpose() + R;
      Eigen::Matrix<double, 15, 3> K = P * H.transpose() * S.inverse();
      if (!learning) K.bottomRows<9>().setZero();
      z += K * (y - H * z);
      const Mat15 IKH = Mat15::Identity() - K * H;
      P = IKH * P * IKH.transpose() + K * R * K.transpose();
      EXPECT_EQ(filter.learns_soft_iron(), learning) << i;
      learnt_at_some_point |= learning;
    }
    worst_x = std::max(worst_x, rel(filter.x(), z.head<6>()));
    worst_P = std::max(worst_P, rel(filter.P(), P.topLeftCorner<6, 6>()));
    const Eigen::MatrixXd C = P.topRightCorner<6, 9>();
    if (C.norm() > 0.0) worst_C = std::max(worst_C, rel(filter.soft_iron_cross_cov(), C));
    worst_ss = std::max(worst_ss, rel(filter.soft_iron_cov(), P.bottomRightCorner<9, 9>()));
    worst_s = std::max(worst_s, (filter.soft_iron_W() - W_of(z)).cwiseAbs().maxCoeff());
  }
  EXPECT_TRUE(learnt_at_some_point);
  EXPECT_LT(worst_x, 1e-7);
  EXPECT_LT(worst_P, 1e-6);
  EXPECT_LT(worst_C, 1e-6);
  EXPECT_LT(worst_ss, 1e-6);
  EXPECT_LT(worst_s, 1e-8);
  EXPECT_LT((filter.hard_iron_body_uT() - hard_iron_uT).norm(), 0.3);
  const Mat3 W = filter.soft_iron_W();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c) EXPECT_NEAR(W(r, c), W_true(r, c), 0.005) << r << c;
}

TEST(MagFilter, BlockFilterEqualsLongDoubleReferenceWithDefaultPrior) {
  // With the default P0 = (800 uT)^2 the first rotation collapses P from ~6e5 to ~1e4 and
  // any double implementation loses digits to cancellation there: a double dense Joseph
  // reference is itself ~2e-8 off. So the reference runs in long double, and the block
  // filter (adjugate S^-1, under 1e-8 worst, ~5e-9 after the collapse with this seed's
  // noise) must do better than that dense double filter.
  if (std::numeric_limits<long double>::digits <= std::numeric_limits<double>::digits)
    GTEST_SKIP() << "long double is no wider than double on this platform";
  for (Propagation form : {Propagation::kExact, Propagation::kFirstOrder}) {
    const ReferenceErrors e = compare_with_dense<long double>(form, 800.0);
    EXPECT_LT(e.worst_x, 1e-8) << static_cast<int>(form);
    EXPECT_LT(e.worst_P, 1e-8) << static_cast<int>(form);
    EXPECT_LT(e.worst_x_late, 7e-9) << static_cast<int>(form);
    EXPECT_LT(e.worst_P_late, 7e-9) << static_cast<int>(form);
  }
}

TEST(MagFilter, GainIsPriorPHtSinv) {
  MagFilterSettings s = paper_settings();
  s.r_uT = 0.4;
  MagFilter filter(s, 50.0);
  Rng rng(402);
  Mat36 H;
  H << Mat3::Identity(), Mat3::Identity();
  for (int i = 0; i < 200; ++i) {
    const Vec3 w = rng.normal3(2.0);
    filter.predict(body_vector_transition(w, 0.01, Propagation::kExact), w, 0.01);
    const StateMat P_prior = filter.P();
    const StateVec x_prior = filter.x();
    const Vec3 mag_body_uT = Vec3(30.0, -10.0, 50.0) + rng.normal3(5.0);
    filter.update(mag_body_uT);
    const Mat3 S = H * P_prior * H.transpose() + s.r_uT * s.r_uT * Mat3::Identity();
    const GainMat K_ref = P_prior * H.transpose() * S.inverse();
    EXPECT_LT(rel(filter.K(), K_ref), 1e-10) << i;
    EXPECT_LT(rel(filter.innovation_cov_uT2(), S), 1e-12) << i;
    const Vec3 nu = mag_body_uT - H * x_prior;
    EXPECT_LT((filter.innovation_uT() - nu).norm(), 1e-9 * nu.norm()) << i;
    EXPECT_LT(rel(filter.x(), x_prior + K_ref * nu), 1e-10) << i;
  }
}

TEST(MagFilter, PhiLayout) {
  MagFilter filter(paper_settings(), 50.0);
  const Mat3 A = body_vector_transition(Vec3(0.3, -0.7, 1.1), 0.01, Propagation::kFirstOrder);
  filter.predict(A, Vec3(0.3, -0.7, 1.1), 0.01);
  const StateMat Phi = filter.Phi();
  using state::kEarthField;
  using state::kHardIron;
  const Mat3 Phi_TT = Phi.block<3, 3>(kEarthField, kEarthField), Phi_Td = Phi.block<3, 3>(kEarthField, kHardIron);
  const Mat3 Phi_dT = Phi.block<3, 3>(kHardIron, kEarthField), Phi_dd = Phi.block<3, 3>(kHardIron, kHardIron);
  EXPECT_EQ((Phi_TT - A).norm(), 0.0);
  EXPECT_EQ((Phi_dd - Mat3::Identity()).norm(), 0.0);
  EXPECT_EQ(Phi_Td.norm(), 0.0);
  EXPECT_EQ(Phi_dT.norm(), 0.0);
  EXPECT_EQ((filter.A() - A).norm(), 0.0);
  // The T block is first: A acts on x.segment(0, 3).
  EXPECT_EQ(state::kEarthField, 0);
  EXPECT_EQ(state::kHardIron, 3);
}

TEST(MagFilter, InitialState) {
  MagFilterSettings s = paper_settings();
  s.p0_range_uT = 700.0;
  MagFilter filter(s, 50.0);
  EXPECT_EQ(filter.x().norm(), 0.0);
  EXPECT_EQ((filter.P() - StateMat::Identity() * 700.0 * 700.0).norm(), 0.0);
  EXPECT_LT((filter.earth_field_3sigma_uT() - Vec3::Constant(2100.0)).norm(), 1e-9);
  filter.update(Vec3(10.0, 20.0, 30.0));
  filter.reset();
  EXPECT_EQ(filter.x().norm(), 0.0);
  EXPECT_EQ((filter.P() - StateMat::Identity() * 700.0 * 700.0).norm(), 0.0);
}

TEST(MagFilter, ExactTransitionPreservesFieldMagnitude) {
  MagFilterSettings s = paper_settings();
  s.propagation = Propagation::kExact;
  MagFilter filter(s, 50.0);
  filter.update(Vec3(30.0, -20.0, 40.0));
  const double norm0 = filter.earth_field_body_uT().norm();
  const Vec3 hard_iron0_uT = filter.hard_iron_body_uT();
  ASSERT_GT(norm0, 10.0);
  Rng rng(403);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 w = rng.normal3(3.0);
    filter.predict(body_vector_transition(w, 0.01, Propagation::kExact), w, 0.01);
  }
  EXPECT_NEAR(filter.earth_field_body_uT().norm() / norm0, 1.0, 1e-12);
  EXPECT_EQ((filter.hard_iron_body_uT() - hard_iron0_uT).norm(), 0.0);  // dT block of Phi is E
}

TEST(MagFilter, FirstOrderTransitionGrowsTheField) {
  // A = E - [theta x] has A^T A = E + [theta x]^T [theta x], so |A T|^2 = |T|^2 + |theta x T|^2:
  // each step grows |T| by sqrt(1 + |theta|^2) when theta is perpendicular to T.
  const Vec3 gyro_body_rad_s(0.0, 0.0, 2.0);
  const double dt_s = 0.01;
  const Vec3 theta = gyro_body_rad_s * dt_s;
  const Mat3 A = body_vector_transition(gyro_body_rad_s, dt_s, Propagation::kFirstOrder);
  EXPECT_LT((A - (Mat3::Identity() - skew(theta))).norm(), 1e-16);
  EXPECT_LT((A.transpose() * A - (Mat3::Identity() + skew(theta).transpose() * skew(theta))).norm(), 1e-16);

  MagFilterSettings s = paper_settings();
  s.propagation = Propagation::kFirstOrder;
  MagFilter filter(s, 50.0);
  filter.update(Vec3(40.0, -30.0, 0.0));  // T in the x-y plane, perpendicular to the rate
  const double growth = std::sqrt(1.0 + theta.squaredNorm());
  double norm = filter.earth_field_body_uT().norm();
  const double norm0 = norm;
  for (int i = 0; i < 1000; ++i) {
    filter.predict(A, gyro_body_rad_s, dt_s);
    const double next = filter.earth_field_body_uT().norm();
    EXPECT_NEAR(next / norm, growth, 1e-14) << i;
    norm = next;
  }
  EXPECT_NEAR(norm / norm0, std::pow(1.0 + theta.squaredNorm(), 500.0), 1e-10);
  EXPECT_GT(norm / norm0, 1.2);  // 1000 steps at 2 rad/s: +22 %

  // A general T grows by sqrt(1 + |theta x T|^2 / |T|^2).
  Rng rng(404);
  for (int i = 0; i < 100; ++i) {
    const Vec3 w = rng.normal3(2.0), T = rng.normal3(30.0);
    const Vec3 AT = body_vector_transition(w, dt_s, Propagation::kFirstOrder) * T;
    EXPECT_NEAR(AT.norm() / T.norm(), std::sqrt(1.0 + (w * dt_s).cross(T).squaredNorm() / T.squaredNorm()), 1e-14);
  }
}

TEST(MagFilter, FirstOrderConvergesToExactAsDtShrinks) {
  const Vec3 gyro_body_rad_s(0.8, -1.2, 2.0);
  auto step_error = [&](double dt_s) {
    return (body_vector_transition(gyro_body_rad_s, dt_s, Propagation::kFirstOrder) -
            body_vector_transition(gyro_body_rad_s, dt_s, Propagation::kExact)).norm();
  };
  // Per step the first-order form drops the [theta x]^2 / 2 term: error O(dt^2), and
  // |[theta x]^2|_F = sqrt(2) |theta|^2.
  for (double dt_s : {1e-2, 5e-3, 2.5e-3}) {
    EXPECT_NEAR(step_error(dt_s) / step_error(dt_s / 2.0), 4.0, 0.01) << dt_s;
    const double theta2 = (gyro_body_rad_s * dt_s).squaredNorm();
    EXPECT_NEAR(step_error(dt_s) / (std::sqrt(2.0) / 2.0 * theta2), 1.0, 0.01) << dt_s;
  }
  // Over a fixed 1 s the accumulated difference is O(dt): halves with dt.
  auto span_error = [&](double dt_s) {
    const int n = static_cast<int>(std::lround(1.0 / dt_s));
    Vec3 T_fo(30.0, -10.0, 40.0), T_ex = T_fo;
    const Mat3 A_fo = body_vector_transition(gyro_body_rad_s, dt_s, Propagation::kFirstOrder);
    const Mat3 A_ex = body_vector_transition(gyro_body_rad_s, dt_s, Propagation::kExact);
    for (int i = 0; i < n; ++i) {
      T_fo = A_fo * T_fo;
      T_ex = A_ex * T_ex;
    }
    return (T_fo - T_ex).norm();
  };
  EXPECT_NEAR(span_error(2e-3) / span_error(1e-3), 2.0, 0.02);
  EXPECT_NEAR(span_error(1e-3) / span_error(5e-4), 2.0, 0.02);
}

// --- Long-run covariance health -----------------------------------------------------------

MotionSettings rest_spin_tumble_cycle(int cycles, double segment_s) {
  MotionSettings m;
  m.initial_euler_deg = Vec3(20.0, 5.0, -10.0);
  m.segments.clear();
  for (int c = 0; c < cycles; ++c) {
    MotionSegment rest;
    rest.type = SegmentType::kStatic;
    rest.duration_s = segment_s;
    MotionSegment spin_x;
    spin_x.type = SegmentType::kSpin;
    spin_x.duration_s = segment_s;
    spin_x.axis_body = Vec3::UnitX();
    spin_x.rate_deg_s = 40.0;
    MotionSegment spin_tilted = spin_x;
    spin_tilted.axis_body = Vec3(0.3, -0.2, 1.0);
    spin_tilted.rate_deg_s = -25.0;
    MotionSegment tumble;
    tumble.type = SegmentType::kTumble;
    tumble.duration_s = segment_s;
    tumble.axis_body = Vec3(0.2, 1.0, 0.1);
    tumble.rate_deg_s = 50.0;
    tumble.axis2_body = Vec3(1.0, 0.0, 0.4);
    tumble.rate2_deg_s = 20.0;
    m.segments.insert(m.segments.end(), {rest, spin_x, spin_tilted, tumble});
  }
  return m;
}

struct HealthReport {
  int checks = 0;
  int llt_failures = 0;
  double min_eigenvalue = 1e300;
  double min_joint_eigenvalue = 1e300;  // with the considered soft iron, over the largest
  double worst_asymmetry = 0.0;  // |P - P^T|_max / |P|_max
  double final_hard_iron_error_uT = 0.0;
  bool aid_started = false;
};

enum class SoftIron { kNone, kConsidered, kLearnt };

HealthReport long_run(bool field_aid, SoftIron soft = SoftIron::kNone) {
  const bool consider_soft_iron = soft != SoftIron::kNone;
  const int cycles = 20;
  const double segment_s = 25.0;  // 20 cycles x 4 segments x 25 s = 2000 s = 200000 steps
  const MotionProfile motion(rest_spin_tumble_cycle(cycles, segment_s));
  const Vec3 T_nav = field_nav_uT();
  GyroSettings gyro;  // default noise, 100 Hz
  MagnetometerSettings mag;
  MagFilterSettings fs = paper_settings();
  fs.field_aid.enabled = field_aid;
  if (consider_soft_iron) {
    // The default filter (projected updates, gate, walks) with a 3 % soft iron considered.
    fs = MagFilterSettings{};
    fs.field_aid.enabled = field_aid;
    fs.soft_iron_sigma = 0.03;
    fs.soft_iron_consider = soft == SoftIron::kConsidered;
    fs.soft_iron_estimate = soft == SoftIron::kLearnt;
    mag.soft_iron << 1.03, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01;
  }
  SensorSimulator sensors(gyro, AccelerometerSettings{}, mag, T_nav);
  EstimatorSetup setup;
  setup.declination_rad = rad(4.0);
  setup.field_aid_inclination_rad = rad(66.0);
  Estimator est(fs, GravityFilterSettings{}, ObservabilitySettings{}, setup);
  Rng rng(405);
  const double dt_s = 1.0 / gyro.rate_hz;
  const int steps = static_cast<int>(cycles * 4 * segment_s / dt_s);
  HealthReport h;
  Mat3 C_prev = motion.at(0.0).C_nav_body;
  for (int k = 0; k <= steps; ++k) {
    const double t_s = k * dt_s;
    const Mat3 C_now = motion.at(t_s).C_nav_body;
    est.step(sensors.sample(t_s, k == 0 ? 0.0 : dt_s, C_prev, C_now, rng));
    C_prev = C_now;
    if (k % 100 != 0 && k != steps) continue;
    const StateMat& P = est.mag().P();
    ++h.checks;
    h.worst_asymmetry = std::max(h.worst_asymmetry, (P - P.transpose()).cwiseAbs().maxCoeff() / P.cwiseAbs().maxCoeff());
    if (Eigen::LLT<StateMat>(P).info() != Eigen::Success) ++h.llt_failures;
    h.min_eigenvalue = std::min(h.min_eigenvalue, Eigen::SelfAdjointEigenSolver<StateMat>(P, Eigen::EigenvaluesOnly).eigenvalues()[0]);
    if (consider_soft_iron) {
      // The joint covariance of [T; dT] and the considered vec S, relative to its largest.
      Eigen::Matrix<double, 15, 15> J;
      J << P, est.mag().soft_iron_cross_cov(), est.mag().soft_iron_cross_cov().transpose(),
          soft == SoftIron::kLearnt ? est.mag().soft_iron_cov()
                                    : Eigen::Matrix<double, 9, 9>::Identity() * (fs.soft_iron_sigma * fs.soft_iron_sigma);
      const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 15, 15>>(J, Eigen::EigenvaluesOnly).eigenvalues();
      h.min_joint_eigenvalue = std::min(h.min_joint_eigenvalue, ev[0] / ev[14]);
    }
  }
  h.final_hard_iron_error_uT = (est.mag().hard_iron_body_uT() - mag.hard_iron_uT).norm();
  h.aid_started = est.field_aid_started();
  return h;
}

TEST(MagFilter, CovarianceStaysSymmetricPositiveDefiniteOverLongMixedRun) {
  const HealthReport h = long_run(false);
  EXPECT_EQ(h.checks, 2001);
  EXPECT_EQ(h.llt_failures, 0);
  EXPECT_GT(h.min_eigenvalue, 0.0);
  EXPECT_LE(h.worst_asymmetry, 1e-12);
  EXPECT_LT(h.final_hard_iron_error_uT, 0.5);  // ends on a tumble: observable
  EXPECT_FALSE(h.aid_started);
}

TEST(MagFilter, JointCovarianceWithAConsideredSoftIronStaysPositive) {
  for (bool aid : {false, true}) {
    const HealthReport h = long_run(aid, SoftIron::kConsidered);
    EXPECT_EQ(h.llt_failures, 0) << aid;
    EXPECT_GT(h.min_eigenvalue, 0.0) << aid;
    EXPECT_GT(h.min_joint_eigenvalue, -1e-12) << aid;
    EXPECT_LE(h.worst_asymmetry, 1e-12) << aid;
    EXPECT_LT(h.final_hard_iron_error_uT, 3.0) << aid;
  }
}

// The same 2000 s with the soft iron learnt (its joint covariance with [T; dT] carried
// through every rest, gap-free spin and tumble, with and without the |T| = B aid).
TEST(MagFilter, JointCovarianceWithALearntSoftIronStaysPositive) {
  for (bool aid : {false, true}) {
    const HealthReport h = long_run(aid, SoftIron::kLearnt);
    EXPECT_EQ(h.llt_failures, 0) << aid;
    EXPECT_GT(h.min_eigenvalue, 0.0) << aid;
    EXPECT_GT(h.min_joint_eigenvalue, -1e-12) << aid;
    EXPECT_LE(h.worst_asymmetry, 1e-12) << aid;
    EXPECT_LT(h.final_hard_iron_error_uT, 0.5) << aid;  // learnt: the considered run's 3 uT is its soft iron's
  }
}

TEST(MagFilter, CovarianceStaysSymmetricPositiveDefiniteWithFieldAid) {
  const HealthReport h = long_run(true);
  EXPECT_EQ(h.llt_failures, 0);
  EXPECT_GT(h.min_eigenvalue, 0.0);
  EXPECT_LE(h.worst_asymmetry, 1e-12);
  EXPECT_LT(h.final_hard_iron_error_uT, 0.5);
  EXPECT_TRUE(h.aid_started);
}

// --- |T| = B aid ---------------------------------------------------------------------------

// Feeds a filter simulated sensor data for `steps` gyro samples at 100 Hz; `each` runs after
// every update.
void drive(MagFilter& filter, const MotionSettings& motion_settings, const Vec3& T_nav, const MagnetometerSettings& mag,
           const GyroSettings& gyro, int steps, const std::function<void(int)>& each) {
  const MotionProfile motion(motion_settings);
  SensorSimulator sensors(gyro, AccelerometerSettings{}, mag, T_nav);
  Rng rng(406);
  const double dt_s = 0.01;
  Mat3 C_prev = motion.at(0.0).C_nav_body;
  for (int k = 0; k < steps; ++k) {
    const double t_s = k * dt_s;
    const Mat3 C_now = motion.at(t_s).C_nav_body;
    const SensorSample s = sensors.sample(t_s, k == 0 ? 0.0 : dt_s, C_prev, C_now, rng);
    if (s.dt_s > 0.0) filter.predict(body_vector_transition(s.gyro_body_rad_s, s.dt_s, Propagation::kExact), s.gyro_body_rad_s, s.dt_s);
    if (s.has_mag) filter.update(s.mag_body_uT);
    each(k);
    C_prev = C_now;
  }
}

MotionSettings level_spin_about_down(double rate_deg_s) {
  MotionSettings m;
  m.initial_euler_deg = Vec3(0.0, 0.0, 0.0);
  MotionSegment spin;
  spin.type = SegmentType::kSpin;
  spin.axis_body = Vec3::UnitZ();
  spin.rate_deg_s = rate_deg_s;
  spin.duration_s = 1e3;
  m.segments = {spin};
  return m;
}

MotionSettings at_rest() {
  MotionSettings m;
  MotionSegment rest;
  rest.type = SegmentType::kStatic;
  rest.duration_s = 1e3;
  m.segments = {rest};
  return m;
}

GyroSettings noiseless_gyro() {
  GyroSettings g;
  g.noise_deg_s = 0.0;
  return g;
}

double second_largest_eigenvalue_TT(const MagFilter& f) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(f.P().block<3, 3>(state::kEarthField, state::kEarthField), Eigen::EigenvaluesOnly);
  Vec3 ev = eig.eigenvalues();
  std::sort(ev.data(), ev.data() + 3, std::greater<double>());
  return ev[1];
}

MagFilterSettings aided(double gate_uT) {
  MagFilterSettings s = paper_settings();
  s.field_aid.enabled = true;
  s.field_aid.gate_uT = gate_uT;
  return s;
}

TEST(MagFilter, FieldAidNeverReadyAtRest) {
  // Ideal gyro: only the sum T + dT is seen, P_TT keeps ~P0/2 in every direction.
  MagFilter ideal(aided(1.0), 50.0);
  int ready = 0;
  drive(ideal, at_rest(), field_nav_uT(), MagnetometerSettings{}, noiseless_gyro(), 3000,
        [&](int) { ready += ideal.field_aid_ready(); });
  EXPECT_EQ(ready, 0);
  EXPECT_GT(second_largest_eigenvalue_TT(ideal), 3e5);
  // Noisy gyro: the filter believes the noise is rotation and gains some (false) knowledge
  // of the split, but after 30 s it is still far from the gate.
  MagFilter noisy(aided(1.0), 50.0);
  drive(noisy, at_rest(), field_nav_uT(), MagnetometerSettings{}, GyroSettings{}, 3000,
        [&](int) { ready += noisy.field_aid_ready(); });
  EXPECT_EQ(ready, 0);
  EXPECT_GT(second_largest_eigenvalue_TT(noisy), 1e3);
}

TEST(MagFilter, FieldAidReadyOnlyOnceSecondEigenvalueIsBelowGate) {
  const double gate_uT = 1.0;
  MagFilter filter(aided(gate_uT), 50.0);
  MagFilter disabled(paper_settings(), 50.0);
  int first_ready = -1, mismatches = 0, disabled_ready = 0;
  drive(filter, level_spin_about_down(30.0), field_nav_uT(), MagnetometerSettings{}, GyroSettings{}, 2000, [&](int k) {
    const bool expected = second_largest_eigenvalue_TT(filter) <= gate_uT * gate_uT;
    if (filter.field_aid_ready() != expected) ++mismatches;
    if (filter.field_aid_ready() && first_ready < 0) first_ready = k;
  });
  drive(disabled, level_spin_about_down(30.0), field_nav_uT(), MagnetometerSettings{}, GyroSettings{}, 2000,
        [&](int) { disabled_ready += disabled.field_aid_ready(); });
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(first_ready, 1);      // not at the start (P0 is huge)
  EXPECT_LT(first_ready, 1000);   // a single-axis spin pins T down in two directions
  EXPECT_EQ(disabled_ready, 0);   // the aid off is never ready
  // The weak direction left is the spin axis (body z, vertical here).
  Eigen::SelfAdjointEigenSolver<Mat3> eig(filter.P().block<3, 3>(state::kEarthField, state::kEarthField));
  EXPECT_GT(std::abs(eig.eigenvectors().col(2).z()), 0.999);
}

TEST(MagFilter, FieldAidGateUsesTheSecondLargestEigenvalue) {
  // A 3 deg turn about body x, then 3 deg about body y: T_z is learnt from both, T_y from
  // the first, T_x only from the second, so the three eigenvalues of P_TT differ (rotations
  // keep the two smallest within a factor 2 of each other; here they differ by ~25 %). A gate
  // between the smallest and the middle one must keep the aid closed, a gate between the
  // middle one and the largest must open it.
  MotionSettings m;
  m.initial_euler_deg = Vec3::Zero();
  MotionSegment about_x;
  about_x.type = SegmentType::kSpin;
  about_x.axis_body = Vec3::UnitX();
  about_x.rate_deg_s = 3.0;
  about_x.duration_s = 1.0;
  MotionSegment about_y = about_x;
  about_y.axis_body = Vec3::UnitY();
  about_y.duration_s = 1.0;
  MotionSegment rest;
  rest.type = SegmentType::kStatic;
  m.segments = {about_x, about_y, rest};
  auto run = [&](double gate_uT) {
    MagFilterSettings s = aided(gate_uT);
    s.q_uT2 = 0.0;  // no process noise: P_TT reflects the motion alone
    MagFilter f(s, 50.0);
    drive(f, m, field_nav_uT(), MagnetometerSettings{}, noiseless_gyro(), 201, [](int) {});  // to the end of the turns
    return f;
  };
  const MagFilter probe = run(1.0);
  const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(probe.P().block<3, 3>(state::kEarthField, state::kEarthField)).eigenvalues();
  ASSERT_GT(ev[1], 1.1 * ev[0]);
  ASSERT_GT(ev[2], 2.0 * ev[1]);
  EXPECT_FALSE(run(std::pow(ev[0] * ev[1], 0.25)).field_aid_ready());  // gate^2 = sqrt(ev0 ev1)
  EXPECT_TRUE(run(std::pow(ev[1] * ev[2], 0.25)).field_aid_ready());
}

TEST(MagFilter, FieldMagnitudeUpdateMovesTowardB) {
  const double B_uT = 50.0;
  MagFilter filter(aided(1.0), B_uT);
  drive(filter, level_spin_about_down(30.0), field_nav_uT(), MagnetometerSettings{}, GyroSettings{}, 1500, [](int) {});
  ASSERT_TRUE(filter.field_aid_ready());
  double miss = std::abs(filter.earth_field_body_uT().norm() - B_uT);
  ASSERT_GT(miss, 1.0);  // the T/dT split along the spin axis is still arbitrary
  const double norm_before = filter.earth_field_body_uT().norm();
  ASSERT_TRUE(filter.update_field_magnitude());
  EXPECT_NEAR(filter.field_aid_innovation_uT(), B_uT - norm_before, 1e-12);
  for (int i = 0; i < 20; ++i) {
    const double next = std::abs(filter.earth_field_body_uT().norm() - B_uT);
    EXPECT_LT(next, miss) << i;
    miss = next;
    filter.update_field_magnitude();
  }
  EXPECT_LT(miss, 1.0);

  // With the aid off the call does nothing.
  MagFilter off(paper_settings(), B_uT);
  off.update(Vec3(10.0, 20.0, 30.0));
  const StateVec x = off.x();
  EXPECT_FALSE(off.update_field_magnitude());
  EXPECT_EQ((off.x() - x).norm(), 0.0);
}

// Runs a level spin about down (ideal gyro: the split of T_z + dT_z stays the prior's half and
// half) with a hard iron whose z puts that split on the wrong side, so the nearer root of
// |T| = B is the wrong one; then aligns and checks the invariants and the chosen root.
void check_alignment(double inclination_deg, double hard_iron_z_uT) {
  const double B_uT = 50.0;
  MagnetometerSettings mag;
  mag.hard_iron_uT = Vec3(15.0, -10.0, hard_iron_z_uT);
  const Vec3 T_nav = field_nav_uT(inclination_deg);
  MagFilter filter(aided(1.0), B_uT);
  drive(filter, level_spin_about_down(30.0), T_nav, mag, noiseless_gyro(), 1500, [](int) {});
  ASSERT_TRUE(filter.field_aid_ready());
  const Vec3 sum_before = filter.earth_field_body_uT() + filter.hard_iron_body_uT();
  const double Tz_before = filter.earth_field_body_uT().z();
  // The filter's split puts T_z on the wrong side: the nearer root would be wrong.
  ASSERT_LT(Tz_before * T_nav.z(), 0.0) << "test setup: expected the split on the wrong side";
  EXPECT_TRUE(filter.align_with_field_map(Vec3::UnitZ(), rad(inclination_deg)));  // level: body down = z
  const Vec3 T = filter.earth_field_body_uT();
  EXPECT_LT((T + filter.hard_iron_body_uT() - sum_before).norm(), 1e-12);
  EXPECT_NEAR(T.norm(), B_uT, 1e-9);
  EXPECT_GT(T.z() * T_nav.z(), 0.0);              // the root whose dip matches
  EXPECT_NEAR(T.z(), T_nav.z(), 0.5);             // and it is the true vertical field
  EXPECT_NEAR(deg(std::asin(T.z() / B_uT)), inclination_deg, 1.0);
}

TEST(MagFilter, AlignWithFieldMapPicksRootMatchingDipNorth) { check_alignment(66.0, -100.0); }

TEST(MagFilter, AlignWithFieldMapPicksRootMatchingDipSouth) { check_alignment(-66.0, 100.0); }

TEST(MagFilter, AlignWithFieldMapIsNoOpWhenBTooSmall) {
  MagFilter filter(aided(1.0), 5.0);  // B below the horizontal field already in T
  drive(filter, level_spin_about_down(30.0), field_nav_uT(), MagnetometerSettings{}, noiseless_gyro(), 1500, [](int) {});
  const StateVec x = filter.x();
  EXPECT_FALSE(filter.align_with_field_map(Vec3::UnitZ(), rad(66.0)));  // the aid does not start
  EXPECT_EQ((filter.x() - x).norm(), 0.0);
}

}  // namespace
}  // namespace magcone
