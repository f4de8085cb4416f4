// Basic value types shared by every stage of globe.
// Positions and sphere points are double precision (the optimizer needs it); images store float.
// Faces are 32-bit vertex index triples, counter-clockwise seen from outside.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(), normalized(): used everywhere
#include <array>
#include <cstdint>

namespace globe {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3d;
using Index = std::int32_t;
using Face = std::array<Index, 3>;
using Quad = std::array<Index, 4>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kFourPi = 4.0 * kPi;

}  // namespace globe
