// Helpers shared by the tests: paths, temporary files, running the ftlab binary.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "control/control_law.h"
#include "model/arm_model.h"
#include "model/arm_state.h"

namespace ftlab::test {

inline std::string SourcePath(const std::string& rel) { return std::string(FTLAB_SOURCE_DIR) + "/" + rel; }

/// Names of the shipped arm (mjcf/arm6.xml); without the FT parts for kinematics-only use.
inline ArmNames ShippedArm(bool with_ft_sensor = true) {
  ArmNames n;
  n.mjcf = SourcePath("mjcf/arm6.xml");
  n.tcp_site = "tcp";
  if (with_ft_sensor) {
    n.ft_site = "ft_site";
    n.force_sensor = "ft_force";
    n.torque_sensor = "ft_torque";
  }
  return n;
}

/// An arm state for a task's tests: joints q at rest, the tool turned 0.3 rad about y_B.
inline ArmState TaskState(const Vec6& q = Vec6::Zero()) {
  ArmState st;
  st.q = q;
  st.qd.setZero();
  st.R_BT = Eigen::AngleAxisd(0.3, Vec3::UnitY()).toRotationMatrix();
  return st;
}

/// A law input at controller sample k of period ts (t = k ts).
inline LawInput SampleAt(long k, double ts) {
  LawInput in;
  in.k = k;
  in.t = k * ts;
  in.dt = ts;
  return in;
}

/// A fresh folder under the build tree, private to the running test (ctest runs tests in parallel
/// processes).
inline std::string TempDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string owner = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  const std::filesystem::path dir = std::filesystem::path(FTLAB_TEST_TMP) / owner / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A CSV file as rows of header -> cell (cells in double quotes may hold commas; "" is a quote).
inline std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
  std::stringstream in(ReadFile(path));
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"', ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        out.push_back(cell), cell.clear();
      } else {
        cell += c;
      }
    }
    out.push_back(cell);
    return out;
  };
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> r;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) r[header[i]] = cells[i];
    rows.push_back(r);
  }
  return rows;
}

/// A numeric column of a time series (header name with its unit, e.g. "tau_act1[N*m]").
inline std::vector<double> CsvColumn(const std::vector<std::map<std::string, std::string>>& rows,
                                     const std::string& name) {
  std::vector<double> out;
  for (const auto& r : rows) out.push_back(std::stod(r.at(name)));
  return out;
}

/// True while an output folder's staging folder (".NAME.staging-*" beside it) exists: a run or
/// study is writing its result set.
inline bool StagingExists(const std::string& out) {
  const std::filesystem::path p(out);
  const std::string prefix = "." + p.filename().string() + ".staging-";
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path())) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
  }
  return false;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command line from the source folder, stdin closed, stdout and stderr captured.
inline CommandResult RunShell(const std::string& command) {
  const std::string cmd = "cd '" + std::string(FTLAB_SOURCE_DIR) + "' && " + command + " </dev/null 2>&1";
  CommandResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof(buf), p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs "ftlab ARGS" from the source folder, with stdin closed (a hang on stdin would show).
inline CommandResult RunFtlab(const std::string& args) {
  return RunShell("'" + std::string(FTLAB_BINARY) + "' " + args);
}

}  // namespace ftlab::test
