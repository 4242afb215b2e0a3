// What the video draws over each replayed sample: the operation's forces at the contact, the
// loads where they act, a contact marker, a legend and the HUD (RenderSpec::overlays); and the
// run's camera, chosen once from its logged path (RenderSpec::camera presets).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "model/arm_model.h"
#include "render/renderer.h"
#include "scenario/scenario.h"
#include "sim/loads.h"

namespace ftlab {

struct RunSeries;

/// Colours of the overlays (RGB), named in the legend and checked by the pixel tests.
namespace overlay_colour {
inline constexpr float kForceMeasured[3] = {1.0f, 0.5f, 0.0f};    // orange
inline constexpr float kForceCommanded[3] = {0.1f, 0.35f, 1.0f};  // blue
inline constexpr float kTorqueMeasured[3] = {0.0f, 0.9f, 0.9f};   // cyan
inline constexpr float kTorqueCommanded[3] = {0.9f, 0.9f, 0.9f};  // white
inline constexpr float kLoad[3] = {1.0f, 0.1f, 0.75f};            // magenta
inline constexpr float kContact[3] = {1.0f, 1.0f, 0.0f};           // yellow
inline constexpr float kPathPlanned[3] = {0.15f, 0.85f, 0.15f};     // green
inline constexpr float kPathTravelled[3] = {0.6f, 0.1f, 1.0f};      // violet
}  // namespace overlay_colour

/// Builds one sample's Overlay from the logged row and the replayed kinematics.
class OverlayComposer {
 public:
  /// `m` is the model the rows are replayed into; scales of 0 are chosen from the run (the
  /// largest commanded force or load about 12 cm long, torque 8 cm: 1-2-5 N per cm).
  OverlayComposer(const Scenario& s, const ArmModel& arm, const mjModel* m,
                  const RunSeries& series, OverlayStyle style, double force_scale,
                  double torque_scale);
  ~OverlayComposer();

  /// Fills `out` for `row`, with d's kinematics at that row; `view_forward` (W) is the camera's
  /// viewing direction (arrows stand beside the tool across it).
  void Compose(const std::vector<double>& row, const mjData* d, const Vec3& view_forward,
               Overlay* out) const;
  /// The points a picture of `row` must show (tool, contact, arrow ends), W.
  void Extent(const std::vector<double>& row, const mjData* d, const Vec3& view_forward,
              std::vector<Vec3>* points) const;

  double force_scale() const { return force_scale_; }    ///< m per N
  double torque_scale() const { return torque_scale_; }  ///< m per N*m
  /// Where the force arrows' heads are at `row` (the contact point, or the TCP without
  /// contact), W; false if the row draws no force.
  bool Anchor(const std::vector<double>& row, const mjData* d, Vec3* anchor_W) const;
  /// Force control with motion: the planned path's start to end, B (0 without a path).
  Vec3 path_direction() const {
    return path_.size() < 2 ? Vec3::Zero() : Vec3(path_.back().planned - path_.front().planned);
  }

 private:
  struct Cols;
  void ComposeContact(const std::vector<double>& row, const mjData* d, const Vec3& view_forward,
                      Overlay* out) const;
  void ComposeTcp(const std::vector<double>& row, const mjData* d, Overlay* out) const;
  void Hud(const std::vector<double>& row, Overlay* out) const;

  const Scenario& s_;
  const ArmModel& arm_;
  const mjModel* m_;
  std::unique_ptr<Cols> c_;
  OverlayStyle style_;
  double force_scale_, torque_scale_, force_per_cm_, torque_per_cm_;
  Vec3 load_dir_ = Vec3::Zero();  // W: the sum of the logged loads (force arrows stand apart)
  bool torques_ = false;  // some force phase commands a torque: torque arrows are drawn
  std::unique_ptr<LoadStage> loads_;
  std::vector<double> stand_off_;  // m, per load: its arrows stay this far from its site
  // Force control with motion: the planned path and the TCP's trace, B, at most ~60 rows of the
  // moving samples (time, planned point, TCP, the surface's outward direction -F_p).
  struct PathPoint {
    double t;
    Vec3 planned, tcp, outward;
  };
  std::vector<PathPoint> path_;
  void ComposePath(const std::vector<double>& row, const mjData* d, Overlay* out) const;
};

/// The run's view: an MJCF camera by name, or the free camera of the preset (auto-framed ones
/// from the logged rows replayed into d). Throws RenderError for an unknown camera.
ViewSpec ResolveView(const RenderSpec& spec, const mjModel* m, mjData* d, const ArmModel& arm,
                     const RunSeries& series, const OverlayComposer& overlays);

}  // namespace ftlab
