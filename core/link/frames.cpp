#include "link/frames.hpp"

#include <cmath>

#include "math/constants.hpp"

namespace kestrel::link {
namespace {

using kestrel::math::kPi;

// R(ned<-enu): 180 degrees about the axis (1, 1, 0)/sqrt(2). R(flu<-frd): 180 degrees about x.
// Both are their own inverses.
constexpr double kSqrtHalf = 0.70710678118654752440;
Eigen::Quaterniond ned_from_enu() { return Eigen::Quaterniond(0.0, kSqrtHalf, kSqrtHalf, 0.0); }
Eigen::Quaterniond flu_from_frd() { return Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0); }

double wrap_pi(double angle) {
    double a = std::fmod(angle, 2.0 * kPi);  // (-2pi, 2pi)
    if (a <= -kPi) a += 2.0 * kPi;
    if (a > kPi) a -= 2.0 * kPi;
    return a;
}

}  // namespace

Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& enu) { return {enu.y(), enu.x(), -enu.z()}; }
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& ned) { return {ned.y(), ned.x(), -ned.z()}; }
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& flu) { return {flu.x(), -flu.y(), -flu.z()}; }
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& frd) { return {frd.x(), -frd.y(), -frd.z()}; }

Eigen::Quaterniond enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu_flu) {
    return ned_from_enu() * q_enu_flu * flu_from_frd();
}
Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned_frd) {
    return ned_from_enu() * q_ned_frd * flu_from_frd();
}

double enu_yaw_to_ned(double yaw_enu) { return wrap_pi(kPi / 2.0 - yaw_enu); }
double ned_yaw_to_enu(double yaw_ned) { return wrap_pi(kPi / 2.0 - yaw_ned); }

std::array<float, 4> to_wire_quaternion(const Eigen::Quaterniond& q) {
    return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
            static_cast<float>(q.z())};
}

Eigen::Quaterniond from_wire_quaternion(const std::array<float, 4>& wxyz) {
    return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

bool is_valid_wire_quaternion(const std::array<float, 4>& wxyz, double tolerance) {
    double norm2 = 0.0;
    for (float v : wxyz) {
        if (!std::isfinite(v)) return false;
        norm2 += static_cast<double>(v) * static_cast<double>(v);
    }
    return std::fabs(std::sqrt(norm2) - 1.0) <= tolerance;
}

}  // namespace kestrel::link
