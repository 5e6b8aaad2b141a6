#pragma once

// 3-vectors and 3x3 matrices over any scalar (double or ad::Dual<N>), with mixed-scalar
// products. Internal to pmpc_model; used by the templated leg recursion of the torso dynamics.

#include <utility>

#include <Eigen/Core>

namespace pmpc::model::ad {

template <typename A, typename B>
using Product = decltype(std::declval<A>() * std::declval<B>());

template <typename T>
struct Vec3 {
  T e[3];
  const T& operator[](int i) const { return e[i]; }
  T& operator[](int i) { return e[i]; }
};

template <typename T>
struct Mat3 {
  T e[3][3];
  const T& operator()(int i, int j) const { return e[i][j]; }
  T& operator()(int i, int j) { return e[i][j]; }
};

inline Vec3<double> fromEigen(const Eigen::Vector3d& v) {
  return {{v[0], v[1], v[2]}};
}
inline Mat3<double> fromEigen(const Eigen::Matrix3d& m) {
  Mat3<double> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out(i, j) = m(i, j);
    }
  }
  return out;
}

template <typename T>
Vec3<T> zeroVec() {
  return {{T(0.0), T(0.0), T(0.0)}};
}
template <typename T>
Mat3<T> identityMat() {
  Mat3<T> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out(i, j) = T(i == j ? 1.0 : 0.0);
    }
  }
  return out;
}
template <typename T>
Mat3<T> zeroMat() {
  Mat3<T> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out(i, j) = T(0.0);
    }
  }
  return out;
}

template <typename A, typename B>
auto operator+(const Vec3<A>& a, const Vec3<B>& b) {
  return Vec3<decltype(a[0] + b[0])>{{a[0] + b[0], a[1] + b[1], a[2] + b[2]}};
}
template <typename A, typename B>
auto operator-(const Vec3<A>& a, const Vec3<B>& b) {
  return Vec3<decltype(a[0] - b[0])>{{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
}
template <typename A, typename B>
auto scale(const A& s, const Vec3<B>& v) {
  return Vec3<Product<A, B>>{{s * v[0], s * v[1], s * v[2]}};
}
template <typename A, typename B>
auto cross(const Vec3<A>& a, const Vec3<B>& b) {
  return Vec3<Product<A, B>>{
      {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
template <typename A, typename B>
auto dot(const Vec3<A>& a, const Vec3<B>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <typename A, typename B>
auto operator*(const Mat3<A>& m, const Vec3<B>& v) {
  Vec3<Product<A, B>> out;
  for (int i = 0; i < 3; ++i) {
    out[i] = m(i, 0) * v[0] + m(i, 1) * v[1] + m(i, 2) * v[2];
  }
  return out;
}
template <typename A, typename B>
auto operator*(const Mat3<A>& a, const Mat3<B>& b) {
  Mat3<Product<A, B>> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
    }
  }
  return out;
}
/// a * b^T
template <typename A, typename B>
auto timesTransposed(const Mat3<A>& a, const Mat3<B>& b) {
  Mat3<Product<A, B>> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out(i, j) = a(i, 0) * b(j, 0) + a(i, 1) * b(j, 1) + a(i, 2) * b(j, 2);
    }
  }
  return out;
}

/// 6-vector [linear; angular] as two 3-vectors.
template <typename T>
struct Spatial {
  Vec3<T> linear;
  Vec3<T> angular;
};

}  // namespace pmpc::model::ad
