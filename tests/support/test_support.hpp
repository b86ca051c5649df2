// Helpers that tests of every layer share: the scalar types of typed tests, their
// names, and hexadecimal renderings so that a failure replays bit for bit. Depends on
// fp/ and geom/ only, so kernel tests can use it without the verifier or the oracle.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::test {

// The scalars every typed test runs over, named "float" and "double" in test names.
using Scalars = ::testing::Types<float, double>;
struct ScalarNames {
  template <class T>
  static std::string GetName(int) {
    return std::string(fp::scalar_name<T>);
  }
};

// %a of the value widened to double (exact for float).
template <class T>
std::string hex(T x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", static_cast<double>(x));
  return buffer;
}
template <class T>
std::string hex(const geom::Vec3<T>& v) {
  return "(" + hex(v.x) + ", " + hex(v.y) + ", " + hex(v.z) + ")";
}

// A vector of T from doubles (the test's literals), each rounded to T.
template <class T>
constexpr geom::Vec3<T> vec(double x, double y, double z) {
  return {static_cast<T>(x), static_cast<T>(y), static_cast<T>(z)};
}

}  // namespace rayrobust::test
