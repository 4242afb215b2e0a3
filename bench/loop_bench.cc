// Cost of ftlab's run loop per physics step (sensing, feedback paths, regulators, J^T map, drives,
// logging) against bare mj_step on the same model and state, printed as a ratio in one run.
//   ftlab_bench_loop [SCENARIO...]   (default: the shipped contact scenarios)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "sim/runner.h"

int main(int argc, char** argv) {
  std::vector<std::string> files(argv + 1, argv + argc);
  if (files.empty()) {
    files = {"scenarios/fig3_positioning.yaml", "scenarios/fig4_force.yaml", "scenarios/fig5_torque.yaml"};
  }
  using Clock = std::chrono::steady_clock;
  std::printf("%-34s %12s %12s %8s %12s\n", "scenario", "ftlab us/st", "mj_step us", "ratio",
              "realtime x");
  for (const std::string& f : files) {
    ftlab::Scenario s = ftlab::LoadScenario(f);
    const ftlab::ArmModel arm = ftlab::PrepareScenario(&s);
    ftlab::RunOptions o;
    o.out_dir = (std::filesystem::temp_directory_path() / "ftlab_bench_loop").string();
    const auto t0 = Clock::now();
    const ftlab::RunResult r = ftlab::RunScenario(s, arm, o);  // with its time series on disk
    const double run_s = std::chrono::duration<double>(Clock::now() - t0).count();
    // Bare stepping of the same model from the same initial state, same number of steps.
    ftlab::MjModelPtr m(mj_copyModel(nullptr, arm.model()));
    m->opt.timestep = s.timestep;
    ftlab::MjDataPtr d(mj_makeData(m.get()));
    for (int i = 0; i < ftlab::kArmDof; ++i) d->qpos[arm.qpos_adr(i)] = s.q0[i];
    mj_forward(m.get(), d.get());
    for (int i = 0; i < ftlab::kArmDof; ++i) d->ctrl[arm.actuator(i)] = d->qfrc_bias[arm.dof_adr(i)];
    const auto t1 = Clock::now();
    for (long k = 0; k < r.steps; ++k) mj_step(m.get(), d.get());
    const double bare_s = std::chrono::duration<double>(Clock::now() - t1).count();
    std::printf("%-34s %12.2f %12.2f %8.2f %12.0f\n", f.c_str(), 1e6 * run_s / r.steps,
                1e6 * bare_s / r.steps, run_s / bare_s, r.sim_time_s / run_s);
  }
  std::filesystem::remove_all(std::filesystem::temp_directory_path() / "ftlab_bench_loop");
  return 0;
}
