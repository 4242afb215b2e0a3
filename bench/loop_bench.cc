// Cost of ftlab's run loop per physics step (sensing, feedback paths, regulators, J^T map, drives,
// logging, metrics, output files) against bare mj_step replaying the very same physics: the run
// records its private model, initial state and per-step inputs (ctrl, xfrc_applied); the replay
// steps a fresh copy with only mj_step and must end in the same state, bit for bit.
//   ftlab_bench_loop [--timestep S] [--repeat N] [--no-outputs] [--set K=V]... [SCENARIO...]
//   (default: the shipped scenarios, at their own timestep; the best of N=3 repeats each)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/allocator.h"
#include "scenario/scenario.h"
#include "sim/runner.h"

int main(int argc, char** argv) {
  ftlab::KeepLargeAllocationsInHeap();  // as the ftlab CLI does
  std::vector<std::string> files;
  std::vector<std::string> sets;
  int repeat = 3;
  bool outputs = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf("Usage: ftlab_bench_loop [--timestep S] [--repeat N] [--no-outputs] [--set K=V]... "
                  "[SCENARIO...]\n"
                  "Cost per physics step of full ftlab runs against bare mj_step replaying the same\n"
                  "physics, as a ratio; the replay must end bit-identical (default: the shipped\n"
                  "scenarios at their own timestep, best of N = 3). Run from the repository's folder.\n");
      return 0;
    }
    if (a == "--timestep" && i + 1 < argc) {
      sets.push_back(std::string("physics.timestep=") + argv[++i]);
    } else if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--no-outputs") {
      outputs = false;
    } else if (a == "--set" && i + 1 < argc) {
      sets.push_back(argv[++i]);
    } else if (a.rfind("--", 0) == 0) {
      std::fprintf(stderr, "ftlab_bench_loop: unknown option '%s' (see --help)\n", a.c_str());
      return 2;
    } else {
      files.push_back(a);
    }
  }
  if (files.empty()) {
    files = {"scenarios/hold.yaml", "scenarios/fig3_positioning.yaml", "scenarios/fig4_force.yaml",
             "scenarios/fig5_torque.yaml"};
  }
  using Clock = std::chrono::steady_clock;
  const auto out = std::filesystem::temp_directory_path() / "ftlab_bench_loop";
  std::printf("%-32s %6s %6s %10s %10s %6s %9s %10s %9s\n", "scenario", "dt ms", "steps",
              "loop us/st", "mj_step us", "ratio", "realtime", "run ms", "fixed ms");
  bool all_same = true;
  for (const std::string& f : files) {
    ftlab::Scenario s;
    std::optional<ftlab::RunPlan> planned;
    try {
      s = ftlab::LoadScenario(f, sets);
      planned.emplace(ftlab::PlanScenario(s));
    } catch (const ftlab::InputError& e) {
      std::fprintf(stderr, "ftlab_bench_loop: %s\n", e.what());
      return 2;
    }
    const ftlab::RunPlan& plan = *planned;
    double run_best = 1e300, bare_best = 1e300, loop_best = 1e300;
    long steps = 0;
    double sim_time = 0;
    for (int r = 0; r < repeat; ++r) {
      ftlab::PhysicsRecord rec;
      ftlab::RunOptions o;
      o.out_dir = out.string();
      o.record = &rec;
      o.write_outputs = outputs;
      const ftlab::RunResult res = ftlab::RunScenario(s, plan, o);  // with all outputs on disk
      run_best = std::min(run_best, res.wall_time_s);
      loop_best = std::min(loop_best, res.loop_time_s);
      steps = res.steps;
      sim_time = res.sim_time_s;
      // Bare replay: the same model, initial state and inputs; only mj_step.
      const mjModel* m = rec.model.get();
      ftlab::MjDataPtr d(mj_makeData(m));
      mj_copyData(d.get(), m, rec.initial.get());
      const size_t n_in = static_cast<size_t>(m->nu + 6 * m->nbody);
      const mjtNum* in = rec.inputs.data();
      const auto t0 = Clock::now();
      for (long k = 0; k < steps; ++k, in += n_in) {
        std::memcpy(d->ctrl, in, sizeof(mjtNum) * m->nu);
        std::memcpy(d->xfrc_applied, in + m->nu, sizeof(mjtNum) * 6 * m->nbody);
        mj_step(m, d.get());
      }
      bare_best = std::min(bare_best, std::chrono::duration<double>(Clock::now() - t0).count());
      const bool same =
          std::equal(rec.final_qpos.begin(), rec.final_qpos.end(), d->qpos) &&
          std::equal(rec.final_qvel.begin(), rec.final_qvel.end(), d->qvel);
      all_same = all_same && same;
    }
    std::printf("%-32s %6.3f %6ld %10.2f %10.2f %6.2f %8.0fx %10.1f %9.1f\n", f.c_str(),
                1e3 * s.timestep, steps, 1e6 * loop_best / steps, 1e6 * bare_best / steps,
                loop_best / bare_best, sim_time / loop_best, 1e3 * run_best,
                1e3 * (run_best - loop_best));
  }
  std::filesystem::remove_all(out);
  std::printf("replay reproduces every run's final state bit for bit: %s\n", all_same ? "yes" : "NO");
  return all_same ? 0 : 1;
}
