#pragma once
// Forward-mode dual numbers: a value with its gradient and Hessian (Dual2) or its gradient only
// (Dual1) with respect to N variables, propagated exactly through +, -, * and smooth scalar
// functions by the chain rule. Used for the small geometric kernels (self-contact) whose
// hand-written Hessians would be long and error-prone; every use is still checked against finite
// differences in tests/fem.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>

namespace softdrone {

template <int N>
struct Dual2 {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  double v = 0.0;
  Vector g = Vector::Zero();
  Matrix h = Matrix::Zero();

  static Dual2 constant(double value) {
    Dual2 d;
    d.v = value;
    return d;
  }
  // Variable I (0-based) with VALUE.
  static Dual2 variable(double value, int i) {
    Dual2 d;
    d.v = value;
    d.g[i] = 1.0;
    return d;
  }
};

template <int N>
Dual2<N> operator+(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r;
  r.v = a.v + b.v;
  r.g = a.g + b.g;
  r.h = a.h + b.h;
  return r;
}

template <int N>
Dual2<N> operator-(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r;
  r.v = a.v - b.v;
  r.g = a.g - b.g;
  r.h = a.h - b.h;
  return r;
}

template <int N>
Dual2<N> operator*(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r;
  r.v = a.v * b.v;
  r.g = a.v * b.g + b.v * a.g;
  r.h = a.v * b.h + b.v * a.h + a.g * b.g.transpose() + b.g * a.g.transpose();
  return r;
}

template <int N>
Dual2<N> operator*(double s, const Dual2<N>& a) {
  Dual2<N> r;
  r.v = s * a.v;
  r.g = s * a.g;
  r.h = s * a.h;
  return r;
}

// f(A) for a scalar function with value F, derivative F1 and second derivative F2 at A.v.
template <int N>
Dual2<N> chain(const Dual2<N>& a, double f, double f1, double f2) {
  Dual2<N> r;
  r.v = f;
  r.g = f1 * a.g;
  r.h = f1 * a.h + f2 * a.g * a.g.transpose();
  return r;
}

// The first-order counterpart: a value with its gradient only, for the evaluations that need no
// Hessian. The same formulas run on either type; chain takes (and ignores) F2 so they can.
template <int N>
struct Dual1 {
  using Vector = Eigen::Matrix<double, N, 1>;
  double v = 0.0;
  Vector g = Vector::Zero();

  static Dual1 constant(double value) {
    Dual1 d;
    d.v = value;
    return d;
  }
  static Dual1 variable(double value, int i) {
    Dual1 d;
    d.v = value;
    d.g[i] = 1.0;
    return d;
  }
};

template <int N>
Dual1<N> operator+(const Dual1<N>& a, const Dual1<N>& b) {
  return {a.v + b.v, a.g + b.g};
}

template <int N>
Dual1<N> operator-(const Dual1<N>& a, const Dual1<N>& b) {
  return {a.v - b.v, a.g - b.g};
}

template <int N>
Dual1<N> operator*(const Dual1<N>& a, const Dual1<N>& b) {
  return {a.v * b.v, a.v * b.g + b.v * a.g};
}

template <int N>
Dual1<N> operator*(double s, const Dual1<N>& a) {
  return {s * a.v, s * a.g};
}

template <int N>
Dual1<N> chain(const Dual1<N>& a, double f, double f1, double /*f2*/) {
  return {f, f1 * a.g};
}

// The symmetric H (N by N) with its negative eigenvalues clamped to zero: the nearest PSD matrix.
template <int N>
Eigen::Matrix<double, N, N> psd_projected(const Eigen::Matrix<double, N, N>& h) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(h);
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
         eig.eigenvectors().transpose();
}

// Writes A's gradient (N) and symmetrised Hessian (N by N, column-major) where non-null; with
// PROJECT_PSD the Hessian's negative eigenvalues are clamped to zero.
template <int N>
void store_derivatives(const Dual2<N>& a, double* gradient, double* hessian, bool project_psd) {
  using Matrix = typename Dual2<N>::Matrix;
  if (gradient) Eigen::Map<typename Dual2<N>::Vector>{gradient} = a.g;
  if (!hessian) return;
  Eigen::Map<Matrix> h{hessian};
  h = 0.5 * (a.h + a.h.transpose());
  if (project_psd) h = psd_projected<N>(h);
}

// A point of dual numbers, and the vector algebra of the geometric kernels on it.
template <int N>
using DualPoint = std::array<Dual2<N>, 3>;

template <int N>
DualPoint<N> sub(const DualPoint<N>& u, const DualPoint<N>& v) {
  return {u[0] - v[0], u[1] - v[1], u[2] - v[2]};
}
template <int N>
DualPoint<N> cross(const DualPoint<N>& u, const DualPoint<N>& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
template <int N>
Dual2<N> dot(const DualPoint<N>& u, const DualPoint<N>& v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}
// The N / 3 points of X (N coordinates, point-major) as the N variables of Dual2<N>.
template <int N>
std::array<DualPoint<N>, N / 3> dual_points(const double* x) {
  std::array<DualPoint<N>, N / 3> points;
  for (int i = 0; i < N; ++i)
    points[static_cast<std::size_t>(i / 3)][static_cast<std::size_t>(i % 3)] =
        Dual2<N>::variable(x[i], i);
  return points;
}

}  // namespace softdrone
