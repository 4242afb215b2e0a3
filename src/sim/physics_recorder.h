// The benchmark's recorder: an observer of every physics step that keeps what MuJoCo saw, so bare
// mj_step can replay the run (ftlab_bench_loop).
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "model/arm_model.h"

namespace ftlab {

/// Reads each physics step of a run, after the drives and loads wrote their inputs and before
/// MuJoCo integrates (mj_step2).
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void OnStep(const mjModel* m, const mjData* d, long step) = 0;
  /// The run's scheduled steps are done (not called for a run that stopped).
  virtual void OnEnd(const mjModel* m, const mjData* d) = 0;
};

/// What the physics saw during a run: the run's private model (timestep, contact stiffness,
/// engaged fixture), the state after the initial mj_forward, and per physics step the inputs
/// (ctrl, then xfrc_applied).
struct PhysicsRecord {
  MjModelPtr model;
  MjDataPtr initial;
  std::vector<mjtNum> inputs;  ///< (nu + 6 nbody) per step
  std::vector<mjtNum> final_qpos, final_qvel;
};

class PhysicsRecorder : public StepObserver {
 public:
  /// Copies the model and the initial state `d` into `record` and sizes its inputs for n_steps
  /// (allocated and touched here, before the loop is timed).
  PhysicsRecorder(PhysicsRecord* record, const mjModel* m, const mjData* d, long n_steps);
  void OnStep(const mjModel* m, const mjData* d, long step) override;
  void OnEnd(const mjModel* m, const mjData* d) override;

 private:
  PhysicsRecord* record_;
  size_t n_inputs_;
};

}  // namespace ftlab
