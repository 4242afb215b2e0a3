// The cost of running a users' law library in a process of its own (sim/batch.cc RunIsolated):
// the same variant of a library-law scenario run in this process (load, plan, run) and through
// RunVariant, which forks it, in one process, alternating, best of R; the per-variant overhead in
// milliseconds and the ratio, for the full run and for a short one (where the fork weighs most),
// and whether both give the same metrics.
//   ftlab_bench_isolation [--repeat R]   (default R = 5; run from the repository's folder with
//                                         FTLAB_LAW_PATH=build/laws)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/allocator.h"
#include "scenario/run_plan.h"
#include "scenario/scenario.h"
#include "sim/batch.h"
#include "sim/runner.h"

int main(int argc, char** argv) {
  ftlab::KeepLargeAllocationsInHeap();
  int repeat = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf("Usage: ftlab_bench_isolation [--repeat R]\n"
                  "fig4_admittance (a law library) run in this process and in a forked one: the\n"
                  "isolation's cost per variant. Run from the repository's folder.\n");
      return 0;
    }
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "ftlab_bench_isolation: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  using Clock = std::chrono::steady_clock;
  const std::string file = "scenarios/fig4_admittance.yaml";
  struct Case {
    const char* label;
    std::vector<std::string> sets;
  };
  const Case cases[] = {{"fig4_admittance (1.8 s)", {}},
                        {"fig4_admittance, 0.1 s", {"duration=0.1", "loads=[]", "expect={}"}}};
  std::printf("%-26s %12s %12s %12s %8s %9s\n", "variant", "in-proc ms", "isolated ms",
              "overhead ms", "ratio", "same");
  bool all_same = true;
  for (const Case& c : cases) {
    double best[2] = {1e300, 1e300};
    std::string metrics[2];
    for (int r = 0; r < repeat; ++r) {
      for (int k = 0; k < 2; ++k) {
        const auto t0 = Clock::now();
        ftlab::RunResult out;
        if (k == 0) {
          ftlab::Scenario s = ftlab::LoadScenario(file, c.sets);
          const ftlab::RunPlan plan = ftlab::PlanScenario(s);
          ftlab::RunOptions o;
          o.write_outputs = false;
          out = ftlab::RunScenario(s, plan, o);
        } else {
          std::string message;
          ftlab::RunVariant(file, c.sets, &out, &message);
        }
        best[k] = std::min(best[k], std::chrono::duration<double>(Clock::now() - t0).count());
        metrics[k] = out.metrics.dump();
      }
    }
    const bool same = metrics[0] == metrics[1] && metrics[0] != "null";
    all_same = all_same && same;
    std::printf("%-26s %12.2f %12.2f %12.2f %8.2f %9s\n", c.label, best[0] * 1e3, best[1] * 1e3,
                (best[1] - best[0]) * 1e3, best[1] / best[0], same ? "yes" : "NO");
  }
  return all_same ? 0 : 1;
}
