#include "io/run_folder.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

namespace ftlab {
namespace {

namespace fs = std::filesystem;

std::string Parent(const std::string& dir) {
  const fs::path p = fs::path(dir).lexically_normal();
  const fs::path parent = (p.filename().empty() ? p.parent_path() : p).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string Base(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

std::string NowUtc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string ReadSmall(int fd) {
  std::string s;
  char buf[512];
  const ssize_t n = pread(fd, buf, sizeof(buf), 0);
  if (n > 0) s.assign(buf, static_cast<size_t>(n));
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

void RemoveAll(const std::string& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& what) {
  MakeDirectories(Parent(dir));
  const std::string path = Parent(dir) + "/." + Base(dir) + ".lock";
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path + ": cannot create the output folder's lock: " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    // The holder writes its line just after locking: wait for it a little.
    for (int i = 0; err == EWOULDBLOCK && i < 50 && (holder = ReadSmall(fd_)).empty(); ++i) {
      usleep(1000);
    }
    close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw IoError("output folder '" + dir + "' is in use by another ftlab (" +
                    (holder.empty() ? std::string("holder unknown") : holder) +
                    "); wait for it to finish or choose another --out");
    }
    throw IoError(path + ": cannot lock: " + std::strerror(err));
  }
  const std::string info = "pid " + std::to_string(getpid()) + ": " + what + ", since " + NowUtc() + "\n";
  // Written over the last holder's line, then cut to length: never an empty file between.
  if (pwrite(fd_, info.data(), info.size(), 0) == static_cast<ssize_t>(info.size())) {
    (void)!ftruncate(fd_, static_cast<off_t>(info.size()));
  }
}

FolderLock::~FolderLock() {
  // The lock file stays: removing it could let a third writer lock a new file while a second
  // one holds the old inode.
  if (fd_ >= 0) close(fd_);
}

std::string Sha256File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read: " + std::strerror(errno));
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr);
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw IoError(path + ": read failed");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx.get(), md, &len);
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) {
    hex += kHex[md[i] >> 4];
    hex += kHex[md[i] & 15];
  }
  return hex;
}

nlohmann::json ManifestFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    const std::string rel = fs::relative(it->path(), dir).generic_string();
    if (rel == "manifest.json") continue;
    files.push_back(rel);
  }
  if (ec) throw IoError(dir + ": cannot list: " + ec.message());
  std::sort(files.begin(), files.end());
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& f : files) {
    const std::string path = dir + "/" + f;
    out.push_back({{"path", f},
                   {"size", static_cast<long long>(fs::file_size(path))},
                   {"sha256", Sha256File(path)}});
  }
  return out;
}

bool IsFtlabArtifact(const std::string& name) {
  static const char* kNames[] = {"timeseries.csv", "metrics.json", "scenario.yaml",
                                 "manifest.json",  "video.mp4",    "frames",
                                 "plots",          "sweep.csv",    "study.csv",
                                 "report.md",      "study.json",   "study.yaml",
                                 "figures"};
  for (const char* n : kNames) {
    if (name == n) return true;
  }
  auto ends = [&](const char* suffix) {
    const size_t n = std::strlen(suffix);
    return name.size() >= n && name.compare(name.size() - n, n, suffix) == 0;
  };
  return ends(".partial") || ends(".partial.mp4") ||
         (name.rfind("part-", 0) == 0 && ends(".json"));
}

std::string VerifyManifest(const std::string& dir) {
  nlohmann::json m;
  try {
    std::ifstream in(dir + "/manifest.json");
    if (!in) return dir + "/manifest.json: missing";
    in >> m;
  } catch (const std::exception& e) {
    return dir + "/manifest.json: not JSON: " + e.what();
  }
  try {
    // The artifacts on disk (a user's own files beside them are not the run's).
    nlohmann::json now = nlohmann::json::array();
    for (const auto& f : ManifestFiles(dir)) {
      const std::string path = f["path"];
      if (IsFtlabArtifact(path.substr(0, path.find('/')))) now.push_back(f);
    }
    if (now != m.at("files")) {
      return dir + ": the files differ from manifest.json (" + std::to_string(now.size()) +
             " files on disk, " + std::to_string(m.at("files").size()) + " listed)";
    }
  } catch (const std::exception& e) {
    return dir + ": " + e.what();
  }
  return "";
}

RunFolderTransaction::RunFolderTransaction(const std::string& dir, const std::string& what)
    : dir_(fs::path(dir).lexically_normal().string()), lock_(dir, what) {
  static std::atomic<unsigned long> counter{0};
  staging_ = Parent(dir_) + "/." + Base(dir_) + ".staging-" + std::to_string(getpid()) + "-" +
             std::to_string(counter++);
  RemoveAll(staging_);
  std::error_code ec;
  fs::create_directory(staging_, ec);
  if (ec) throw IoError(staging_ + ": cannot create the staging folder: " + ec.message());
}

RunFolderTransaction::~RunFolderTransaction() { RemoveAll(staging_); }

void RunFolderTransaction::Publish(nlohmann::json info) {
  if (published_) throw IoError(dir_ + ": published twice");
  info["format"] = "ftlab-manifest/1";
  info["created"] = NowUtc();
  info["files"] = ManifestFiles(staging_);
  WriteFileAtomic(staging_ + "/manifest.json", info.dump(2) + "\n");
  std::error_code ec;
  const bool exists = fs::exists(dir_, ec);
  if (exists && !fs::is_directory(dir_, ec)) {
    throw IoError(dir_ + ": exists and is no folder (expected an output folder)");
  }
  if (!exists) {
    if (std::rename(staging_.c_str(), dir_.c_str()) != 0) {
      throw IoError(dir_ + ": cannot publish: " + std::strerror(errno));
    }
    published_ = true;
    return;
  }
  // One rename swaps the two folders: no moment shows a mixed or missing set.
  if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS) {
      throw IoError(dir_ + ": cannot publish: " + std::strerror(errno));
    }
    // A file system without the exchange: two renames (the old set is kept until the new one
    // is in place).
    const std::string old = staging_ + ".old";
    if (std::rename(dir_.c_str(), old.c_str()) != 0 ||
        std::rename(staging_.c_str(), dir_.c_str()) != 0) {
      throw IoError(dir_ + ": cannot publish: " + std::strerror(errno));
    }
    fs::rename(old, staging_, ec);
  }
  published_ = true;
  // staging_ now holds the old folder: keep what is not ours, drop the old artifacts.
  for (const auto& e : fs::directory_iterator(staging_, ec)) {
    const std::string name = e.path().filename().string();
    if (!IsFtlabArtifact(name)) fs::rename(e.path(), fs::path(dir_) / name, ec);
  }
  RemoveAll(staging_);
}

void UpdateManifest(const std::string& dir, const std::vector<std::string>& changed,
                    const nlohmann::json& info) {
  nlohmann::json m;
  {
    std::ifstream in(dir + "/manifest.json");
    if (in) {
      try {
        in >> m;
      } catch (const std::exception&) {
        m = nlohmann::json();
      }
    }
  }
  if (!m.is_object() || !m.contains("files")) {
    m = {{"format", "ftlab-manifest/1"}, {"status", "unknown (no manifest before)"}};
    m["files"] = ManifestFiles(dir);
  } else {
    auto is_changed = [&](const std::string& path) {
      for (const std::string& c : changed) {
        if (path == c || path.rfind(c + "/", 0) == 0) return true;
      }
      return false;
    };
    nlohmann::json files = nlohmann::json::array();
    for (const auto& f : m["files"]) {
      if (!is_changed(f.value("path", ""))) files.push_back(f);
    }
    for (const auto& f : ManifestFiles(dir)) {
      if (is_changed(f["path"].get<std::string>())) files.push_back(f);
    }
    std::sort(files.begin(), files.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
      return a["path"].get<std::string>() < b["path"].get<std::string>();
    });
    m["files"] = files;
  }
  for (const auto& [k, v] : info.items()) m[k] = v;
  m["updated"] = NowUtc();
  WriteFileAtomic(dir + "/manifest.json", m.dump(2) + "\n");
}

std::string ReserveTimestampedFolder(const std::string& base) {
  MakeDirectories(base);
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", &tm);
  for (int n = 1; n < 10000; ++n) {
    const std::string name = n == 1 ? stamp : std::string(stamp) + "-" + std::to_string(n);
    std::error_code ec;
    if (fs::exists(fs::path(base) / name, ec)) continue;
    const std::string lock = base + "/." + name + ".lock";
    const int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      close(fd);
      return base + "/" + name;
    }
    if (errno != EEXIST) throw IoError(lock + ": cannot create: " + std::strerror(errno));
  }
  throw IoError(base + ": no free run folder name for " + stamp);
}

void PointLatest(const std::string& base, const std::string& dir) {
  const std::string link = base + "/latest";
  const std::string tmp = base + "/.latest." + std::to_string(getpid());
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_directory_symlink(fs::path(dir).filename(), tmp, ec);
  if (ec) throw IoError(tmp + ": cannot create the latest link: " + ec.message());
  if (std::rename(tmp.c_str(), link.c_str()) != 0) {
    const int err = errno;
    fs::remove(tmp, ec);
    throw IoError(link + ": cannot replace the latest link: " + std::strerror(err));
  }
}

void ReplaceArtifact(const std::string& dir, const std::string& name, const std::string& fresh) {
  const std::string target = dir + "/" + name;
  std::error_code ec;
  if (fs::exists(target, ec) &&
      renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    RemoveAll(fresh);  // now the old one
    return;
  }
  if (fs::is_directory(target, ec)) RemoveAll(target);
  if (std::rename(fresh.c_str(), target.c_str()) != 0) {
    throw IoError(target + ": cannot replace: " + std::strerror(errno));
  }
}

}  // namespace ftlab
