// A 6R arm in a MuJoCo model, found by name: joints, motors, TCP site and the 6-axis FT sensor.
#pragma once

#include "common/errors.h"
#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "common/types.h"
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftlab {

/// Bad model input (missing file, compile error, missing or misplaced site/sensor/joint).
/// The message names the MJCF file and what was expected. Maps to exit code 2.
class ModelError : public InputError {
 public:
  using InputError::InputError;
};

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Names of the parts a controller needs; any 6-DOF MJCF with force+torque site sensors works.
struct ArmNames {
  std::string mjcf;           ///< path of the MJCF file (absolute or relative to the cwd)
  std::string tcp_site;       ///< tool centre point site
  std::string ft_site;        ///< FT sensor site on a welded body between flange and tool;
                              ///< "" = kinematics only (no FT parts resolved, e.g. for IK)
  std::string force_sensor;   ///< MJCF `force` sensor on ft_site
  std::string torque_sensor;  ///< MJCF `torque` sensor on ft_site
  std::vector<std::string> joints;  ///< the 6 hinges base->TCP; empty = found automatically
};

constexpr int kArmDof = 6;
// (Vec6 from common/types.h)

/// Whether `body` is `root` or below it in m's kinematic tree (root < 0: none is; the world, 0,
/// holds every body). The tool side of the sensor is InSubtree(m, arm.ft_body(), body).
bool InSubtree(const mjModel* m, int root, int body);

/// Loads and checks a model. Immutable after Load; make one mjData per run or thread.
class ArmModel {
 public:
  /// Compiles names.mjcf and resolves every name. Throws ModelError naming the file and the part.
  static ArmModel Load(const ArmNames& names);

  /// Wraps an already compiled model (for tests with inline MJCF). `label` names it in errors.
  static ArmModel FromModel(MjModelPtr model, const ArmNames& names, const std::string& label);

  const mjModel* model() const { return model_.get(); }
  MjDataPtr MakeData() const;

  int joint(int i) const { return joint_[i]; }        ///< joint id of arm joint i (base->tip)
  int qpos_adr(int i) const { return qpos_adr_[i]; }  ///< index in qpos
  int dof_adr(int i) const { return dof_adr_[i]; }    ///< index in qvel/qfrc
  int actuator(int i) const { return actuator_[i]; }  ///< motor actuator driving joint i
  double gear(int i) const { return gear_[i]; }       ///< motor gear: joint torque = gear * ctrl
  const Vec6& torque_limit() const { return torque_limit_; }  ///< N*m (inf if unlimited)
  const Vec6& q_min() const { return q_min_; }                ///< rad
  const Vec6& q_max() const { return q_max_; }                ///< rad
  int tcp_site() const { return tcp_site_; }
  int ft_site() const { return ft_site_; }
  int ft_body() const { return ft_body_; }      ///< welded body holding ft_site
  int base_body() const { return base_body_; }  ///< parent body of the first arm joint: frame B
  /// Orientation of the base frame B in the world W (the base does not move).
  const Mat3& R_WB() const { return R_WB_; }
  int force_adr() const { return force_adr_; }  ///< sensordata index of the force sensor (3)
  int torque_adr() const { return torque_adr_; }  ///< sensordata index of the torque sensor (3)
  /// Mass below the sensor (subtree of ft_body: sensor's tool side + tool), kg.
  double tool_mass() const { return ft_body_ >= 0 ? model_->body_subtreemass[ft_body_] : 0.0; }
  bool has_ft_sensor() const { return ft_site_ >= 0; }
  const std::string& label() const { return label_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }

 private:
  ArmModel() = default;
  void Resolve(const ArmNames& names);
  void ResolveJoints(const ArmNames& names, int tcp_body);
  [[noreturn]] void Fail(const std::string& what) const;

  std::shared_ptr<mjModel> model_;
  std::string label_;
  std::array<int, kArmDof> joint_{}, qpos_adr_{}, dof_adr_{}, actuator_{};
  std::array<double, kArmDof> gear_{};
  Vec6 torque_limit_, q_min_, q_max_;
  std::vector<std::string> joint_names_;
  int tcp_site_ = -1, ft_site_ = -1, ft_body_ = -1, base_body_ = -1;
  Mat3 R_WB_ = Mat3::Identity();
  int force_adr_ = -1, torque_adr_ = -1;
};

}  // namespace ftlab
