#include "render/overlays.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "model/arm_state.h"
#include "render/framing.h"
#include "render/replay.h"
#include "render/renderer.h"

namespace ftlab {
namespace {

// The 1-2-5 value nearest to x > 0 (in ratio).
double Nice(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  double best = p, err = 1e300;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double e = std::abs(std::log(m * p / x));
    if (e < err) {
      err = e;
      best = m * p;
    }
  }
  return best;
}

void SetRgba(const float rgb[3], float alpha, float out[4]) {
  out[0] = rgb[0];
  out[1] = rgb[1];
  out[2] = rgb[2];
  out[3] = alpha;
}

Overlay::Arrow MakeArrow(const Vec3& from, const Vec3& vec, const float rgb[3], float alpha,
                         double width) {
  Overlay::Arrow a{from, vec, {}, width};
  SetRgba(rgb, alpha, a.rgba);
  return a;
}

Overlay::Label MakeLabel(const float rgb[3], const char* fmt, ...) __attribute__((format(printf, 2, 3)));
Overlay::Label MakeLabel(const float rgb[3], const char* fmt, ...) {
  char buf[160];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  return {{rgb[0], rgb[1], rgb[2]}, buf};
}

// An arrow whose head (or tail) is at `at`, on the `outward` side: a push into the surface ends
// there, a pull starts there.
Overlay::Arrow StandingArrow(const Vec3& at, const Vec3& vec, const Vec3& outward, const float rgb[3],
                             double width) {
  const bool push = vec.dot(outward) <= 0;
  return MakeArrow(push ? Vec3(at - vec) : at, vec, rgb, 1.0f, width);
}

// How far from a site its load arrows stay: 10 mm beyond the widest round part (radius) or box
// half-size of the geoms on the site's body.
double StandOff(const mjModel* m, const std::string& site) {
  const int s = mj_name2id(m, mjOBJ_SITE, site.c_str());
  double r = 0;
  for (int g = 0; s >= 0 && g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != m->site_bodyid[s]) continue;
    const mjtNum* size = m->geom_size + 3 * g;
    r = std::max(r, m->geom_type[g] == mjGEOM_BOX ? std::max({size[0], size[1], size[2]}) : size[0]);
  }
  return r + 0.01;
}

constexpr double kForceWidth = 0.0065, kTorqueWidth = 0.005, kLoadWidth = 0.008;  // m
constexpr double kBeside = 0.04, kBesideStep = 0.028;         // m: arrows' offsets from the axis

}  // namespace

struct OverlayComposer::Cols {
  int t, phase, F_r[3], F_p[3], T_r[3], T_p[3], contact[3], normal[3], Fn, Ft, n, t_touch;
  int path_s, path_v, ref[3], tcp[3];
  Vec3 Get(const std::vector<double>& row, const int* c) const {
    if (c[0] < 0) return Vec3::Constant(NAN);
    return Vec3(row[c[0]], row[c[1]], row[c[2]]);
  }
  double Get(const std::vector<double>& row, int c) const { return c < 0 ? NAN : row[c]; }
};

OverlayComposer::OverlayComposer(const Scenario& s, const ArmModel& arm, const mjModel* m,
                                 const RunSeries& series, OverlayStyle style, double force_scale,
                                 double torque_scale)
    : s_(s), arm_(arm), m_(m), c_(std::make_unique<Cols>()), style_(style) {
  Cols& c = *c_;
  const char* ax[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    c.F_r[a] = series.Col(std::string("F_r") + ax[a]);
    c.F_p[a] = series.Col(std::string("F_p") + ax[a]);
    c.T_r[a] = series.Col(std::string("T_r") + ax[a]);
    c.T_p[a] = series.Col(std::string("T_p") + ax[a]);
    c.contact[a] = series.Col(std::string("contact_") + ax[a]);
    c.normal[a] = series.Col(std::string("contact_n") + ax[a]);
    c.ref[a] = series.Col(std::string("tcp_ref_") + ax[a]);
    c.tcp[a] = series.Col(std::string("tcp_") + ax[a]);
  }
  c.path_s = series.Col("path_s");
  c.path_v = series.Col("path_v");
  c.t = series.Col("t");
  c.phase = series.Col("phase");
  c.Fn = series.Col("F_contact_n");
  c.Ft = series.Col("F_contact_t");
  c.n = series.Col("n_contacts");
  c.t_touch = series.Col("t_touch");
  const int lf = series.Col("load_F_Wx");
  for (const std::vector<double>& r : series.rows) {
    if (lf >= 0 && std::isfinite(r[lf]) && std::isfinite(r[lf + 1]) && std::isfinite(r[lf + 2])) {
      load_dir_ += Vec3(r[lf], r[lf + 1], r[lf + 2]);
    }
  }
  // Scales from the run: its largest force (commanded, measured in force phases, loads).
  // Scales from the run: its largest commanded force and torque and loads (measured ones only
  // without any: an impact spike would shrink every arrow).
  double f_max = 0, t_max = 0, f_meas = 0, t_meas = 0;
  for (const std::vector<double>& r : series.rows) {
    const Vec3 Fp = c.Get(r, c.F_p), Tp = c.Get(r, c.T_p);
    if (!Fp.allFinite()) continue;
    f_max = std::max(f_max, Fp.norm());
    if (Tp.allFinite()) t_max = std::max(t_max, Tp.norm());
    f_meas = std::max(f_meas, c.Get(r, c.F_r).norm());
    t_meas = std::max(t_meas, c.Get(r, c.T_r).norm());
  }
  torques_ = t_max > 0;
  for (const LoadEvent& l : s.loads) {
    f_max = std::max(f_max, l.force.norm());
    t_max = std::max(t_max, l.torque.norm());
  }
  if (!(f_max > 0)) f_max = std::isfinite(f_meas) ? f_meas : 0;
  if (!(t_max > 0)) t_max = std::isfinite(t_meas) ? t_meas : 0;
  force_per_cm_ = Nice(std::max(f_max, 1e-3) / 12.0);
  torque_per_cm_ = Nice(std::max(t_max, 1e-4) / 8.0);
  force_scale_ = force_scale > 0 ? force_scale : 0.01 / force_per_cm_;
  torque_scale_ = torque_scale > 0 ? torque_scale : 0.01 / torque_per_cm_;
  force_per_cm_ = 0.01 / force_scale_;
  torque_per_cm_ = 0.01 / torque_scale_;
  if (style == OverlayStyle::kTcp) {  // the earlier overlays' fixed scales
    force_scale_ = force_scale > 0 ? force_scale : 0.01;
    torque_scale_ = torque_scale > 0 ? torque_scale : 0.1;
  }
  // The path: the moving rows, about 60 of them evenly spread (and the last).
  std::vector<size_t> moving;
  for (size_t i = 0; i < series.rows.size(); ++i) {
    if (c.Get(series.rows[i], c.path_v) > 0) moving.push_back(i);
  }
  const size_t every = std::max<size_t>(1, moving.size() / 60);
  for (size_t j = 0; j < moving.size(); ++j) {
    if (j % every != 0 && j + 1 != moving.size()) continue;
    const std::vector<double>& r = series.rows[moving[j]];
    const Vec3 Fp = c.Get(r, c.F_p);
    path_.push_back({c.Get(r, c.t), c.Get(r, c.ref), c.Get(r, c.tcp),
                     Fp.norm() > 0 ? Vec3(-Fp.normalized()) : Vec3::UnitZ()});
  }
  for (const LoadEvent& l : s.loads) stand_off_.push_back(StandOff(m, l.site));
  if (!s.loads.empty()) {
    loads_ = std::make_unique<LoadStage>(s.loads, arm, m, s.timestep);
    // Touch-relative loads start from the logged first touch (exact: it is a controller sample).
    for (const std::vector<double>& r : series.rows) {
      const double tt = c.Get(r, c.t_touch);
      if (std::isfinite(tt)) {
        loads_->Touch(std::lround(tt / s.timestep));
        break;
      }
    }
  }
}

OverlayComposer::~OverlayComposer() = default;

bool OverlayComposer::Anchor(const std::vector<double>& row, const mjData* d, Vec3* anchor) const {
  const Cols& c = *c_;
  if (!c.Get(row, c.F_p).allFinite()) return false;  // force phases only
  const Mat3 R_WB = BodyRotation(d, arm_.base_body());
  const Vec3 p_WB(d->xpos + 3 * arm_.base_body());
  const Vec3 p = c.Get(row, c.contact);
  *anchor = p.allFinite() ? Vec3(R_WB * p + p_WB) : Vec3(d->site_xpos + 3 * arm_.tcp_site());
  return true;
}

void OverlayComposer::Compose(const std::vector<double>& row, const mjData* d,
                              const Vec3& view_forward, Overlay* out) const {
  out->Clear();
  if (style_ == OverlayStyle::kNone) return;
  if (style_ == OverlayStyle::kTcp) {
    ComposeTcp(row, d, out);
  } else {
    ComposeContact(row, d, view_forward, out);
  }
  Hud(row, out);
}

void OverlayComposer::ComposeContact(const std::vector<double>& row, const mjData* d,
                                     const Vec3& view_forward, Overlay* out) const {
  using namespace overlay_colour;
  const Cols& c = *c_;
  const Mat3 R_WB = BodyRotation(d, arm_.base_body());
  const Vec3 Fp = R_WB * c.Get(row, c.F_p), Tp = R_WB * c.Get(row, c.T_p);
  const Vec3 Fr = R_WB * c.Get(row, c.F_r), Tr = R_WB * c.Get(row, c.T_r);
  const bool commanded = Fp.allFinite();
  Vec3 anchor;
  if (Anchor(row, d, &anchor) && Fr.allFinite()) {
    const Vec3 n_B = c.Get(row, c.normal);
    const bool contact = n_B.allFinite();
    // Outward: from the surface into the tool; without contact, against the commanded force.
    Vec3 outward = contact ? Vec3(R_WB * n_B)
                           : commanded && Fp.norm() > 1e-9 ? Vec3(-Fp.normalized())
                                                           : Vec3(-Fr.normalized());
    if (!outward.allFinite()) outward = Vec3::UnitZ();
    // Beside the tool: across the force (the outward normal) and the line of sight.
    Vec3 side = outward.cross(view_forward);
    if (side.norm() < 0.2) side = outward.cross(Vec3::UnitZ());
    if (side.norm() < 0.2) side = outward.cross(Vec3::UnitX());
    side.normalize();
    if (side.dot(load_dir_) < 0) side = -side;  // away from where the main load comes in
    const Vec3 a1 = anchor + kBeside * side, a2 = anchor + (kBeside + kBesideStep) * side;
    out->arrows.push_back(StandingArrow(a1, Fr * force_scale_, outward, kForceMeasured, kForceWidth));
    out->legend.push_back(MakeLabel(kForceMeasured, "measured F  %.2f N", Fr.norm()));
    if (commanded) {
      out->arrows.push_back(StandingArrow(a2, Fp * force_scale_, outward, kForceCommanded, kForceWidth));
      out->legend.push_back(MakeLabel(kForceCommanded, "commanded F_p  %.2f N", Fp.norm()));
    }
    if (torques_) {  // the run commands a torque
      const Vec3 b1 = anchor - kBeside * side, b2 = anchor - (kBeside + kBesideStep) * side;
      out->arrows.push_back(StandingArrow(b1, Tr * torque_scale_, outward, kTorqueMeasured, kTorqueWidth));
      out->legend.push_back(MakeLabel(kTorqueMeasured, "measured T  %.3f N*m", Tr.norm()));
      if (commanded && Tp.allFinite()) {
        out->arrows.push_back(
            StandingArrow(b2, Tp * torque_scale_, outward, kTorqueCommanded, kTorqueWidth));
        out->legend.push_back(MakeLabel(kTorqueCommanded, "commanded T_p  %.3f N*m", Tp.norm()));
      }
    }
    if (contact) {
      Overlay::Marker disc{anchor + 0.0005 * outward, outward, 0.025, 0.001, {}};
      SetRgba(kContact, 1.0f, disc.rgba);
      out->markers.push_back(disc);
      out->legend.push_back(MakeLabel(kContact, "contact  %.2f N normal, %.2f N friction",
                                      c.Get(row, c.Fn), c.Get(row, c.Ft)));
    }
  }
  ComposePath(row, d, out);
  // Each active load where it acts: a force pushes on its point, a torque turns about it.
  if (loads_) {
    const long n = std::lround(c.Get(row, c.t) / s_.timestep) - 1;  // the step logged with the row
    for (size_t k = 0; n >= 0 && k < loads_->size(); ++k) {
      Vec3 p, f, tq;
      double shape;
      if (!loads_->Active(k, d, n, &p, &f, &tq, &shape)) continue;
      // A force's head stops short of its point, a torque's tail starts off it: outside the
      // body they act on.
      const double off = stand_off_[k];
      if (f.norm() > 0) {
        const Vec3 head = p - off * f.normalized();
        out->arrows.push_back(MakeArrow(head - f * force_scale_, f * force_scale_, kLoad, 1.0f, kLoadWidth));
      }
      if (tq.norm() > 0) {
        out->arrows.push_back(MakeArrow(p + off * tq.normalized(), tq * torque_scale_, kLoad, 1.0f, kLoadWidth));
      }
      const std::string& name = s_.loads[k].name;
      if (tq.norm() > 0 && f.norm() > 0) {
        out->legend.push_back(MakeLabel(kLoad, "load %s  %.2f N, %.3f N*m", name.c_str(), f.norm(), tq.norm()));
      } else if (tq.norm() > 0) {
        out->legend.push_back(MakeLabel(kLoad, "load %s  %.3f N*m", name.c_str(), tq.norm()));
      } else {
        out->legend.push_back(MakeLabel(kLoad, "load %s  %.2f N", name.c_str(), f.norm()));
      }
    }
  }
  if (!out->arrows.empty()) {
    const float grey[3] = {0.25f, 0.25f, 0.25f};
    const bool any_torque = torques_ || std::any_of(s_.loads.begin(), s_.loads.end(),
                                                    [](const LoadEvent& l) { return l.torque.norm() > 0; });
    if (any_torque) {
      out->legend.push_back(MakeLabel(grey, "arrows: 1 cm = %g N, %g N*m", force_per_cm_, torque_per_cm_));
    } else {
      out->legend.push_back(MakeLabel(grey, "arrows: 1 cm = %g N", force_per_cm_));
    }
  }
}

// The planned path (green) and, up to this row, the TCP's trace (violet): lines 2.5 and 4 mm off
// the surface (the trace in front), so the part under the tool shows.
void OverlayComposer::ComposePath(const std::vector<double>& row, const mjData* d, Overlay* out) const {
  using namespace overlay_colour;
  if (path_.size() < 2) return;
  const Mat3 R_WB = BodyRotation(d, arm_.base_body());
  const Vec3 p_WB(d->xpos + 3 * arm_.base_body());
  auto W = [&](const Vec3& p_B, const Vec3& out_B, double off) {
    return Vec3(R_WB * (p_B + off * out_B) + p_WB);
  };
  const double t = c_->Get(row, c_->t);
  for (size_t j = 0; j + 1 < path_.size(); ++j) {
    const PathPoint &a = path_[j], &b = path_[j + 1];
    Overlay::Segment planned{W(a.planned, a.outward, 0.0025), W(b.planned, b.outward, 0.0025), 3.0, {}};
    SetRgba(kPathPlanned, 1.0f, planned.rgba);
    out->segments.push_back(planned);
    if (b.t <= t) {
      Overlay::Segment trace{W(a.tcp, a.outward, 0.004), W(b.tcp, b.outward, 0.004), 4.0, {}};
      SetRgba(kPathTravelled, 1.0f, trace.rgba);
      out->segments.push_back(trace);
    }
  }
  out->legend.push_back(MakeLabel(kPathPlanned, "path: planned"));
  if (path_.front().t <= t) out->legend.push_back(MakeLabel(kPathTravelled, "path: travelled"));
}

void OverlayComposer::ComposeTcp(const std::vector<double>& row, const mjData* d, Overlay* out) const {
  // The earlier overlays: arrows along the tool ending at the TCP, wider than the tool.
  const Cols& c = *c_;
  const Vec3 Fr_B = c.Get(row, c.F_r);
  if (!std::isfinite(Fr_B.x())) return;
  const Mat3 R_WB = BodyRotation(d, arm_.base_body());
  const Vec3 p(d->site_xpos + 3 * arm_.tcp_site());
  const Vec3 Fr = R_WB * Fr_B, Fp = R_WB * c.Get(row, c.F_p);
  const Vec3 Tr = R_WB * c.Get(row, c.T_r), Tp = R_WB * c.Get(row, c.T_p);
  const float red[3] = {0.95f, 0.55f, 0.0f}, green[3] = {0.1f, 0.9f, 0.2f};
  const float blue[3] = {0.1f, 0.3f, 0.95f}, cyan[3] = {0.2f, 0.8f, 0.9f};
  auto add = [&](const Vec3& from, const Vec3& vec, const float* rgb, float alpha, double w) {
    if (vec.allFinite()) out->arrows.push_back(MakeArrow(from, vec, rgb, alpha, w));
  };
  add(p - Fp * force_scale_, Fp * force_scale_, green, 0.35f, 0.03);
  add(p - Fr * force_scale_, Fr * force_scale_, red, 1.0f, 0.023);
  add(p, Tp * torque_scale_, cyan, 0.6f, 0.006);
  add(p, Tr * torque_scale_, blue, 1.0f, 0.004);
}

void OverlayComposer::Hud(const std::vector<double>& row, Overlay* out) const {
  const Cols& c = *c_;
  const int k = static_cast<int>(c.Get(row, c.phase));
  const std::string name =
      k >= 0 && k < static_cast<int>(s_.phases.size()) ? s_.phases[k].name : "";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "t = %.4f s  (x%g slower)\nphase: %s", c.Get(row, c.t),
                s_.render.slow_motion, name.c_str());
  out->hud_left = buf;
  const Vec3 Fr = c.Get(row, c.F_r), Fp = c.Get(row, c.F_p);
  const Vec3 Tr = c.Get(row, c.T_r), Tp = c.Get(row, c.T_p);
  if (!std::isfinite(Fr.x())) return;
  const Vec3 dF = Fp - Fr, dT = Tp - Tr;
  std::snprintf(buf, sizeof(buf), "|F| %.3f N\n|dF| %.3f N\n|T| %.4f N*m\n|dT| %.4f N*m",
                Fr.norm(), dF.norm(), Tr.norm(), dT.norm());
  out->hud_right = buf;
}

void OverlayComposer::Extent(const std::vector<double>& row, const mjData* d,
                             const Vec3& view_forward, std::vector<Vec3>* points) const {
  points->push_back(Vec3(d->site_xpos + 3 * arm_.tcp_site()));
  points->push_back(Vec3(d->site_xpos + 3 * arm_.ft_site()));
  Overlay ov;
  Compose(row, d, view_forward, &ov);
  for (const Overlay::Arrow& a : ov.arrows) {
    points->push_back(a.from);
    points->push_back(a.from + a.vec);
  }
  for (const Overlay::Marker& k : ov.markers) points->push_back(k.center);
  for (const Overlay::Segment& k : ov.segments) points->push_back(k.from);
}

ViewSpec ResolveView(const RenderSpec& spec, const mjModel* m, mjData* d, const ArmModel& arm,
                     const RunSeries& series, const OverlayComposer& overlays) {
  ViewSpec v;
  const CameraSpec& c = spec.camera;
  if (!c.name.empty()) {
    v.fixed_id = mj_name2id(m, mjOBJ_CAMERA, c.name.c_str());
    if (v.fixed_id < 0) throw RenderError("camera '" + c.name + "' not found in the model");
    return v;
  }
  const CameraSpec cell;
  switch (c.preset) {
    case CameraPreset::kFree:
    case CameraPreset::kTrack:
      v.free = {c.lookat, c.distance, c.azimuth, c.elevation, c.preset == CameraPreset::kTrack};
      return v;
    case CameraPreset::kCell:
      v.free = {cell.lookat, cell.distance, cell.azimuth, cell.elevation, false};
      return v;
    default:
      break;
  }
  // Auto-framed: the force phases' rows (the whole run for `path`, or without one), at most
  // ~240 of them evenly spread.
  const JointColumns jc(series);
  const int fp = series.Col("F_px"), lf = series.Col("load_F_Wx"), tp = series.Col("T_px");
  std::vector<size_t> rows;
  const bool path = c.preset == CameraPreset::kPath;
  for (size_t i = 0; i < series.rows.size(); ++i) {
    if (path || (fp >= 0 && std::isfinite(series.rows[i][fp]))) rows.push_back(i);
  }
  if (rows.empty()) {
    for (size_t i = 0; i < series.rows.size(); ++i) rows.push_back(i);
  }
  const size_t stride = std::max<size_t>(1, rows.size() / 240);
  std::vector<size_t> pick;
  for (size_t i = 0; i < rows.size(); i += stride) pick.push_back(rows[i]);
  if (pick.back() != rows.back()) pick.push_back(rows.back());

  FramingInput in;
  in.fovy_deg = m->vis.global.fovy;
  in.aspect = static_cast<double>(spec.width) / spec.height;
  if (c.preset == CameraPreset::kOblique) {
    in.around_deg = 40;
    in.elevation_deg = -35;
  }
  Vec3 first_tcp = Vec3::Zero(), last_tcp = Vec3::Zero();
  int elbow = -1;  // the body the arm's third joint turns
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_qposadr[j] == arm.qpos_adr(2)) elbow = m->jnt_bodyid[j];
  }
  for (size_t i : pick) {
    const std::vector<double>& r = series.rows[i];
    ReplayRow(arm, jc, r, d);
    const Mat3 R_WB = BodyRotation(d, arm.base_body());
    const Vec3 tcp(d->site_xpos + 3 * arm.tcp_site());
    if (i == pick.front()) first_tcp = tcp;
    last_tcp = tcp;
    in.points.push_back(tcp);
    in.points.push_back(Vec3(d->site_xpos + 3 * arm.ft_site()));
    if (elbow >= 0) in.arm_dir += Vec3(d->xpos + 3 * elbow) - tcp;
    if (!path && fp >= 0 && std::isfinite(r[fp])) in.force_dir += R_WB * Vec3(r[fp], r[fp + 1], r[fp + 2]);
    if (!path && lf >= 0) in.load_dir += Vec3(r[lf], r[lf + 1], r[lf + 2]);
    if (!path && tp >= 0 && std::isfinite(r[tp])) in.torque_dir += R_WB * Vec3(r[tp], r[tp + 1], r[tp + 2]);
  }
  if (path) in.force_dir = last_tcp - first_tcp;
  if (!path) in.path_dir = BodyRotation(d, arm.base_body()) * overlays.path_direction();
  in.away_from = Vec3(d->xpos + 3 * arm.base_body());
  // First the direction (from the tool alone), then the extent with the arrows as drawn from it.
  FreeCamera cam = FrameSide(in);
  Vec3 f, u, r;
  FreeCameraAxes(cam, &f, &u, &r);
  for (size_t i : pick) {
    ReplayRow(arm, jc, series.rows[i], d);
    overlays.Extent(series.rows[i], d, f, &in.points);
  }
  v.free = FrameSide(in);
  return v;
}

}  // namespace ftlab
