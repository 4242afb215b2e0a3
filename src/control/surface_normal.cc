#include "control/surface_normal.h"

#include <algorithm>
#include <cmath>

namespace ftlab {
namespace {

// The force without its component along v: the normal force (F = -N n + f v/|v|).
Vec3 WithoutFriction(const Vec3& F, const Vec3& v) { return F - (F.dot(v) / v.squaredNorm()) * v; }

// x without its component along the unit n.
Vec3 Tangent(const Vec3& x, const Vec3& n) { return x - x.dot(n) * n; }

}  // namespace

Vec3 NormalFromSlidingForce(const Vec3& F, const Vec3& v) {
  const Vec3 u = WithoutFriction(F, v);
  return -u / u.norm();
}

SurfaceNormalEstimator::SurfaceNormalEstimator(const Vec3& n0, const SurfaceNormalOptions& options)
    : o_(options), n_(n0.normalized()), out_(n_) {}

const Vec3& SurfaceNormalEstimator::Update(const Vec3& F, const Vec3& v, double dt, bool moving) {
  updated_ = false;
  const double tau_pre = o_.time_constant / 5;
  const double alpha = tau_pre > 0 ? 1.0 - std::exp(-dt / tau_pre) : 1.0;
  if (!started_) {
    F_ = F;
    started_ = true;
  }
  F_ += alpha * (F - F_);
  v_ += alpha * (v - v_);
  const double speed = v_.norm();
  if (!moving || !(speed >= o_.min_speed)) return out_;
  const Vec3 u = WithoutFriction(F_, v_);
  const double N = u.norm();
  // A normal force pushing into the surface (against the current estimate).
  if (!(N >= o_.min_force) || u.dot(n_) >= 0) return out_;
  // The tracker: predict along the curvature, correct by the innovation (in the tangent plane).
  const Vec3 n_pred = (n_ + c_ * speed * dt).normalized();
  Vec3 m = -u / N;
  if (o_.plane.squaredNorm() > 0) m = Tangent(m, o_.plane).normalized();
  const Vec3 e = Tangent(m - n_pred, n_pred);
  const double w = o_.time_constant > 0 ? dt / o_.time_constant : 1.0;  // omega dt
  n_ = (n_pred + std::min(1.0, 2 * w) * e).normalized();
  c_ = Tangent(c_ + (w * w / (speed * dt)) * e, n_);
  // Advanced by the pre-filter's lag behind a ramp: (1 - alpha) / alpha samples (tau_pre - dt/2).
  out_ = (n_ + c_ * speed * (dt * (1 - alpha) / alpha)).normalized();
  updated_ = true;
  return out_;
}

}  // namespace ftlab
