#pragma once
// Messages' fixed arrays to and from Eigen: the one place a process converts
// a topic's fields (std::array<double, N> in the generated types) into the
// vectors and quaternions its library takes, and back.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>

namespace hyq::runtime {

// N consecutive values of `a` from `offset` as a vector.
template <int N, class Array>
Eigen::Matrix<double, N, 1> to_vector(const Array& a, std::size_t offset = 0) {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data() + offset);
}
template <class Array>
Eigen::Vector3d to_vec3(const Array& a, std::size_t offset = 0) {
  return to_vector<3>(a, offset);
}
// A quaternion stored w, x, y, z (the order of every topic).
template <class Array>
Eigen::Quaterniond to_quaternion(const Array& a) {
  return Eigen::Quaterniond(a[0], a[1], a[2], a[3]);
}
// Writes v into `a` from `offset`.
template <class Array, class Derived>
void put(Array& a, const Eigen::MatrixBase<Derived>& v, std::size_t offset = 0) {
  for (Eigen::Index i = 0; i < v.size(); ++i) a[offset + static_cast<std::size_t>(i)] = v[i];
}
template <class Array>
void put(Array& a, const Eigen::Quaterniond& q) {
  a[0] = q.w();
  a[1] = q.x();
  a[2] = q.y();
  a[3] = q.z();
}

}  // namespace hyq::runtime
