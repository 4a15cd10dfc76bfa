#include "softdrone/fem/node_triangle_invariants.hpp"

#include <Eigen/Geometry>

namespace softdrone {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;

// [v]x, the matrix of v x (.).
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

struct Edges {
  Eigen::Vector3d u, e1, e2;
};

Edges edges(const double* x) {
  const Eigen::Map<const Eigen::Vector3d> p(x), a(x + 3), b(x + 6), c(x + 9);
  return {p - a, b - a, c - a};
}

}  // namespace

NodeTriangleInvariants node_triangle_invariants(const double* x) {
  const Edges z = edges(x);
  return {z.e1.dot(z.e1), z.e2.dot(z.e2), z.e1.dot(z.e2),
          z.u.dot(z.e1),  z.u.dot(z.e2),  z.u.dot(z.e1.cross(z.e2))};
}

void node_triangle_chain(const double* x, const Eigen::Matrix<double, 6, 1>& f_s,
                         const Eigen::Matrix<double, 6, 6>& f_ss, double* gradient,
                         double* hessian) {
  const auto [u, e1, e2] = edges(x);
  // J = ds/dz over z = (u, e1, e2) (9 variables; blocks of 3).
  Eigen::Matrix<double, 6, 9> j = Eigen::Matrix<double, 6, 9>::Zero();
  j.block<1, 3>(0, 3) = 2.0 * e1.transpose();
  j.block<1, 3>(1, 6) = 2.0 * e2.transpose();
  j.block<1, 3>(2, 3) = e2.transpose();
  j.block<1, 3>(2, 6) = e1.transpose();
  j.block<1, 3>(3, 0) = e1.transpose();
  j.block<1, 3>(3, 3) = u.transpose();
  j.block<1, 3>(4, 0) = e2.transpose();
  j.block<1, 3>(4, 6) = u.transpose();
  j.block<1, 3>(5, 0) = e1.cross(e2).transpose();
  j.block<1, 3>(5, 3) = e2.cross(u).transpose();
  j.block<1, 3>(5, 6) = u.cross(e1).transpose();
  // x = (p, a, b, c) -> z: u = p - a, e1 = b - a, e2 = c - a.
  Eigen::Matrix<double, 9, 12> l = Eigen::Matrix<double, 9, 12>::Zero();
  for (int k = 0; k < 3; ++k) l.block<3, 3>(3 * k, 3).diagonal().setConstant(-1.0);
  l.block<3, 3>(0, 0).setIdentity();
  l.block<3, 3>(3, 6).setIdentity();
  l.block<3, 3>(6, 9).setIdentity();
  if (gradient) {
    const Eigen::Matrix<double, 9, 1> g_z = j.transpose() * f_s;
    Eigen::Map<Eigen::Matrix<double, 12, 1>>{gradient} = l.transpose() * g_z;
  }
  if (!hessian) return;
  Matrix9d h = j.transpose() * f_ss * j;
  // sum_k F_k d2s_k/dz2: the dot products' constant blocks and the triple product's cross
  // matrices (d(e1 x e2)/de1 = -[e2]x, d(e1 x e2)/de2 = [e1]x, d(e2 x u)/de2 = -[u]x).
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  h.block<3, 3>(3, 3) += 2.0 * f_s[0] * identity;
  h.block<3, 3>(6, 6) += 2.0 * f_s[1] * identity;
  const Eigen::Matrix3d ue1 = f_s[3] * identity - f_s[5] * cross_matrix(e2);
  const Eigen::Matrix3d ue2 = f_s[4] * identity + f_s[5] * cross_matrix(e1);
  const Eigen::Matrix3d e1e2 = f_s[2] * identity - f_s[5] * cross_matrix(u);
  h.block<3, 3>(0, 3) += ue1;
  h.block<3, 3>(3, 0) += ue1.transpose();
  h.block<3, 3>(0, 6) += ue2;
  h.block<3, 3>(6, 0) += ue2.transpose();
  h.block<3, 3>(3, 6) += e1e2;
  h.block<3, 3>(6, 3) += e1e2.transpose();
  Eigen::Map<Eigen::Matrix<double, 12, 12>>{hessian} = l.transpose() * h * l;
}

}  // namespace softdrone
