#pragma once
// The small vector vocabulary of the engine: positions, velocities and forces of grains, stored
// as arrays of Vec3 (the force loop reads them directly).
#include <cmath>

namespace fl::granular {

struct Vec3 {
  double x, y, z;
  bool operator==(const Vec3&) const = default;  // exact equality (restart tests)
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double k, const Vec3& a) { return {k * a.x, k * a.y, k * a.z}; }
inline Vec3& operator+=(Vec3& a, const Vec3& b) { a.x += b.x; a.y += b.y; a.z += b.z; return a; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double norm2(const Vec3& a) { return dot(a, a); }

}  // namespace fl::granular
