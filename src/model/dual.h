#pragma once

// Forward-mode dual number with a fixed number of directions (internal to pmpc_model).
//
// Why our own type and not Eigen's AutoDiffScalar: the torso-dynamics derivatives mix two
// derivative sizes (3 joint-angle directions for poses and inertias, 12 directions for the
// velocity-dependent terms of a leg), and a Dual<3> times Dual<12> product embeds the smaller
// gradient without widening every pose computation to 12 directions. Fixed-size Eigen vectors
// hold the gradients, so nothing allocates. See `pmpc bench model` for the resulting timings.

#include <cmath>
#include <type_traits>

#include <Eigen/Core>

namespace pmpc::model::ad {

template <int N>
struct Dual {
  using Gradient = Eigen::Matrix<double, N, 1>;
  double value = 0.0;
  Gradient grad = Gradient::Zero();

  Dual() = default;
  Dual(double v) : value(v) {}  // NOLINT: constants convert implicitly
  Dual(double v, const Gradient& g) : value(v), grad(g) {}
  static Dual variable(double v, int direction) {
    Dual d(v);
    d.grad[direction] = 1.0;
    return d;
  }
  Dual& operator+=(const Dual& o) {
    value += o.value;
    grad += o.grad;
    return *this;
  }
};

template <int N>
Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  return {a.value + b.value, a.grad + b.grad};
}
template <int N>
Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  return {a.value - b.value, a.grad - b.grad};
}
template <int N>
Dual<N> operator-(const Dual<N>& a) {
  return {-a.value, -a.grad};
}
template <int N>
Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  return {a.value * b.value, a.value * b.grad + b.value * a.grad};
}
template <int N>
Dual<N> operator*(const Dual<N>& a, double b) {
  return {a.value * b, b * a.grad};
}
template <int N>
Dual<N> operator*(double a, const Dual<N>& b) {
  return {a * b.value, a * b.grad};
}
template <int N>
Dual<N> operator+(const Dual<N>& a, double b) {
  return {a.value + b, a.grad};
}
template <int N>
Dual<N> operator+(double a, const Dual<N>& b) {
  return {a + b.value, b.grad};
}
template <int N>
Dual<N> operator-(const Dual<N>& a, double b) {
  return {a.value - b, a.grad};
}
template <int N>
Dual<N> operator-(double a, const Dual<N>& b) {
  return {a - b.value, -b.grad};
}

// Mixed sizes: the M directions of the smaller dual are the FIRST M directions of the larger.
template <int M, int N, typename = std::enable_if_t<(M < N)>>
Dual<N> operator*(const Dual<M>& a, const Dual<N>& b) {
  Dual<N> out{a.value * b.value, a.value * b.grad};
  out.grad.template head<M>() += b.value * a.grad;
  return out;
}
template <int M, int N, typename = std::enable_if_t<(M < N)>>
Dual<N> operator*(const Dual<N>& b, const Dual<M>& a) {
  return a * b;
}
template <int M, int N, typename = std::enable_if_t<(M < N)>>
Dual<N> operator+(const Dual<M>& a, const Dual<N>& b) {
  Dual<N> out = b;
  out.value += a.value;
  out.grad.template head<M>() += a.grad;
  return out;
}
template <int M, int N, typename = std::enable_if_t<(M < N)>>
Dual<N> operator+(const Dual<N>& b, const Dual<M>& a) {
  return a + b;
}
template <int M, int N, typename = std::enable_if_t<(M < N)>>
Dual<N> operator-(const Dual<N>& b, const Dual<M>& a) {
  Dual<N> out = b;
  out.value -= a.value;
  out.grad.template head<M>() -= a.grad;
  return out;
}

template <int M, int N, typename = std::enable_if_t<(M < N)>>
Dual<N> operator-(const Dual<M>& a, const Dual<N>& b) {
  Dual<N> out{a.value - b.value, -b.grad};
  out.grad.template head<M>() += a.grad;
  return out;
}

template <int N>
Dual<N> sin(const Dual<N>& a) {
  return {std::sin(a.value), std::cos(a.value) * a.grad};
}
template <int N>
Dual<N> cos(const Dual<N>& a) {
  return {std::cos(a.value), -std::sin(a.value) * a.grad};
}

inline double valueOf(double x) {
  return x;
}
template <int N>
double valueOf(const Dual<N>& x) {
  return x.value;
}

}  // namespace pmpc::model::ad
