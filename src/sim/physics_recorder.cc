#include "sim/physics_recorder.h"

namespace ftlab {

PhysicsRecorder::PhysicsRecorder(PhysicsRecord* record, const mjModel* m, const mjData* d,
                                 long n_steps)
    : record_(record), n_inputs_(static_cast<size_t>(m->nu + 6 * m->nbody)) {
  record_->model.reset(mj_copyModel(nullptr, m));
  record_->initial.reset(mj_makeData(m));
  mj_copyData(record_->initial.get(), m, d);
  record_->inputs.assign(n_inputs_ * static_cast<size_t>(n_steps), 0.0);
}

void PhysicsRecorder::OnStep(const mjModel* m, const mjData* d, long step) {
  mjtNum* in = record_->inputs.data() + n_inputs_ * static_cast<size_t>(step);
  mju_copy(in, d->ctrl, m->nu);
  mju_copy(in + m->nu, d->xfrc_applied, 6 * m->nbody);
}

void PhysicsRecorder::OnEnd(const mjModel* m, const mjData* d) {
  record_->final_qpos.assign(d->qpos, d->qpos + m->nq);
  record_->final_qvel.assign(d->qvel, d->qvel + m->nv);
}

}  // namespace ftlab
