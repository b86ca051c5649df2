// What kernel tests of every family say about a case and an answer: the primitives and
// the hits in hexadecimal floats, the answer bit for bit, and the assertions "a hit at t"
// and "a miss" with the whole answer in the failure message. Depends on fp/, geom/ and
// kernels/ only: kernel tests need neither the verifier nor the oracle.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <tuple>

#include "rayrobust/kernels/bilinear.hpp"
#include "rayrobust/kernels/convex.hpp"
#include "rayrobust/kernels/cylinder.hpp"
#include "rayrobust/kernels/plane.hpp"
#include "rayrobust/kernels/sphere.hpp"
#include "rayrobust/kernels/triangle.hpp"
#include "support/test_support.hpp"

namespace rayrobust::test {

// The whole case in hexadecimal floats, so that a failure can be replayed bit for bit.
template <class T>
std::string describe(const geom::Ray<T>& ray, const geom::Triangle<T>& tri) {
  return "ray " + hex(ray) + ", triangle " + hex(tri.v0) + " " + hex(tri.v1) + " " + hex(tri.v2);
}
template <class T>
std::string describe(const geom::Ray<T>& ray, const geom::Sphere<T>& sphere) {
  return "ray " + hex(ray) + ", sphere " + hex(sphere.centre) + " r " + hex(sphere.radius);
}

// Every field of an answer, floating-point ones as their encoding: two answers are the
// same bit for bit when these are equal (a miss's t included).
template <class T>
auto answer_bits(const kernels::TriangleHit<T>& h) {
  return std::tuple{h.hit, bits(h.t), bits(h.b0), bits(h.b1), bits(h.b2)};
}
template <class T>
auto answer_bits(const kernels::BilinearHit<T>& h) {
  return std::tuple{h.hit, bits(h.t), bits(h.u), bits(h.v)};
}
template <class T>
auto answer_bits(const kernels::ParameterHit<T>& h) {  // sphere, plane, quadric, box
  return std::tuple{h.hit, bits(h.t)};
}
template <class T>
auto answer_bits(const kernels::CylinderHit<T>& h) {
  return std::tuple{h.hit, bits(h.t), h.part};
}
template <class T>
auto answer_bits(const kernels::ConvexHit<T>& h) {
  return std::tuple{h.hit, bits(h.t), h.face};
}

template <class Hit>
bool same_bits(const Hit& a, const Hit& b) {
  return answer_bits(a) == answer_bits(b);
}

// An answer in hexadecimal floats; a miss says only that.
template <class T>
std::string describe(const kernels::TriangleHit<T>& hit) {
  if (!hit.hit) return "miss";
  return "hit t = " + hex(hit.t) + ", b = (" + hex(hit.b0) + ", " + hex(hit.b1) + ", " +
         hex(hit.b2) + ")";
}
template <class T>
std::string describe(const kernels::CylinderHit<T>& hit) {
  return hit.hit ? "hit t = " + hex(hit.t) + " part " + std::to_string(hit.part) : "miss";
}
template <class T>
std::string describe(const kernels::ConvexHit<T>& hit) {
  return hit.hit ? "hit t = " + hex(hit.t) + " face " + std::to_string(hit.face) : "miss";
}
template <class Hit>
std::string describe(const Hit& hit) {  // the families whose answer is t alone
  return hit.hit ? "hit t = " + hex(hit.t) : "miss";
}

// x within max_ulps of want; at 0, bit for bit (so +0 is not -0).
template <class T>
bool within_ulps(T x, T want, std::uint64_t max_ulps) {
  return max_ulps == 0 ? bits(x) == bits(want) : fp::ulp_distance(x, want) <= max_ulps;
}

// A hit at t within max_ulps (0: bit for bit).
template <class Hit, class T>
::testing::AssertionResult hits_at(const Hit& hit, T t, std::uint64_t max_ulps = 0) {
  if (!hit.hit) return ::testing::AssertionFailure() << "miss, expected t = " << hex(t);
  if (within_ulps(hit.t, t, max_ulps)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << describe(hit) << ", expected t = " << hex(t) << " within " << max_ulps << " ULPs";
}

template <class Hit>
::testing::AssertionResult misses(const Hit& hit) {
  if (!hit.hit) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << describe(hit);
}

// The names the kernel tests write unqualified, for their
// `using namespace test::kernel_test_names;`: rays and vectors, the literals' vectors, and
// the assertions "a hit at t" and "a miss".
namespace kernel_test_names {
using geom::Ray;
using geom::Vec3;
using test::hits_at;
using test::misses;
using test::vec;
}  // namespace kernel_test_names

}  // namespace rayrobust::test
