#include "io/run_folder.h"

#include <signal.h>
#include <sys/stat.h>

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
#include <mutex>
#include <set>

#include "io/input_file.h"
#include "io/output_path.h"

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

namespace {

// The manifest entries of top-level entry `top` of `dir` (a file, or a folder's files), paths
// relative to `dir`; nothing for a link or a special file.
nlohmann::json EntriesOf(const std::string& dir, const std::string& top) {
  const std::string path = dir + "/" + top;
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  nlohmann::json out = nlohmann::json::array();
  if (fs::is_directory(st)) {
    for (auto f : ManifestFiles(path)) {
      f["path"] = top + "/" + f["path"].get<std::string>();
      out.push_back(f);
    }
  } else if (fs::is_regular_file(st)) {
    out.push_back({{"path", top},
                   {"size", static_cast<long long>(fs::file_size(path))},
                   {"sha256", Sha256File(path)}});
  }
  return out;
}

void SortByPath(nlohmann::json* files) {
  std::sort(files->begin(), files->end(), [](const nlohmann::json& x, const nlohmann::json& y) {
    return x["path"].get<std::string>() < y["path"].get<std::string>();
  });
}

// "" if `m` has the shape ftlab writes: format, and files as [{path, size, sha256}].
std::string ManifestShape(const nlohmann::json& m) {
  if (!m.is_object() || m.value("format", std::string()) != "ftlab-manifest/1") {
    return "not ftlab's manifest (expected \"format\": \"ftlab-manifest/1\")";
  }
  if (!m.contains("files") || !m["files"].is_array()) return "its files are no list";
  for (const auto& f : m["files"]) {
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string() || !f.contains("size") ||
        !f["size"].is_number_unsigned() || !f.contains("sha256") || !f["sha256"].is_string()) {
      return "an entry of its files is no {path, size, sha256} (changed by hand?)";
    }
    const std::string p = f["path"];
    if (p.empty() || p[0] == '/' || p.find("..") != std::string::npos) {
      return "its files list '" + p + "', which is no path inside the folder";
    }
  }
  return "";
}

// DIR/manifest.json as JSON, null if absent; IoError if it is no regular file (a
// FIFO would block) or over 64 MiB.
nlohmann::json ReadManifestJson(const std::string& dir) {
  const std::string path = dir + "/manifest.json";
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (!fs::exists(st)) return nullptr;
  if (!fs::is_regular_file(st)) throw IoError(path + ": is no regular file (expected ftlab's manifest)");
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(ReadInputFile(path, 64 * kMiB, "manifest"));
  } catch (const nlohmann::json::exception&) {
    throw IoError(path + ": not JSON (expected ftlab's manifest; it was changed by hand?)");
  }
  const std::string bad = ManifestShape(m);
  if (!bad.empty()) throw IoError(path + ": " + bad);
  return m;
}

}  // namespace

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
    // The files on disk under the listed entries (a user's own entries beside them are not
    // the set's; a file added inside a listed folder is).
    std::set<std::string> tops;
    for (const auto& f : m.at("files")) {
      const std::string path = f.at("path");
      tops.insert(path.substr(0, path.find('/')));
    }
    nlohmann::json now = nlohmann::json::array();
    for (const std::string& top : tops) {
      for (const auto& f : EntriesOf(dir, top)) now.push_back(f);
    }
    SortByPath(&now);
    if (now != m.at("files")) {
      return dir + ": the files differ from manifest.json (" + std::to_string(now.size()) +
             " files on disk, " + std::to_string(m.at("files").size()) + " listed)";
    }
  } catch (const std::exception& e) {
    return dir + ": " + e.what();
  }
  return "";
}

namespace {

// A staging folder of this output whose writer is gone (SIGKILL): ".NAME.staging-PID-K[.old]".
bool StaleStaging(const std::string& entry, const std::string& base) {
  const std::string prefix = "." + base + ".staging-";
  if (entry.rfind(prefix, 0) != 0) return false;
  const std::string rest = entry.substr(prefix.size());
  const size_t dash = rest.find('-');
  if (dash == 0 || dash == std::string::npos || dash > 9) return false;
  const std::string pid = rest.substr(0, dash);
  if (pid.find_first_not_of("0123456789") != std::string::npos) return false;
  return kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH;
}

std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

namespace {
std::mutex g_staging_mu;
std::set<std::string>& LiveStaging() {
  static auto* s = new std::set<std::string>();  // never destroyed: used at an emergency stop
  return *s;
}
}  // namespace

void RemoveStagingOf(const std::string& dir, pid_t pid) {
  const std::string parent = Parent(dir), prefix = "." + Base(dir) + ".staging-" + std::to_string(pid) + "-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) RemoveAll(e.path().string());
  }
}

void RemoveStagingFolders() {
  std::lock_guard<std::mutex> lock(g_staging_mu);
  for (const std::string& s : LiveStaging()) RemoveAll(s);
}

RunFolderTransaction::RunFolderTransaction(const std::string& dir, const std::string& what,
                                           const std::vector<std::string>& writes)
    : dir_(fs::path(dir).lexically_normal().string()),
      lock_((ClaimOutputFolder(dir, writes, "output folder"), dir), what) {
  static std::atomic<unsigned long> counter{0};
  const std::string parent = Parent(dir_), base = Base(dir_);
  // Under the lock: the staging folders of killed writers of this folder are removed.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (StaleStaging(name, base)) RemoveAll(e.path().string());
  }
  staging_ = parent + "/." + base + ".staging-" + std::to_string(getpid()) + "-" +
             std::to_string(counter++);
  RemoveAll(staging_);
  fs::create_directory(staging_, ec);
  if (ec) throw IoError(staging_ + ": cannot create the staging folder: " + ec.message());
  std::lock_guard<std::mutex> lock(g_staging_mu);
  LiveStaging().insert(staging_);
}

RunFolderTransaction::~RunFolderTransaction() {
  std::lock_guard<std::mutex> lock(g_staging_mu);
  LiveStaging().erase(staging_);
  if (!staging_.empty()) RemoveAll(staging_);  // only the new set's files: never published
}

// Swaps folders `a` and `b` in one rename; on a file system without the exchange (NFS), in two,
// the old set kept until the new one is in place. IoError if neither works.
static void ExchangeFolders(const std::string& a, const std::string& b) {
  if (renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0) return;
  if (errno != EINVAL && errno != ENOSYS) {
    throw IoError(b + ": cannot publish: " + std::strerror(errno));
  }
  const std::string old = a + ".old";
  if (std::rename(b.c_str(), old.c_str()) != 0) {
    throw IoError(b + ": cannot publish: " + std::strerror(errno));
  }
  if (std::rename(a.c_str(), b.c_str()) != 0) {
    const int err = errno;
    std::rename(old.c_str(), b.c_str());
    throw IoError(b + ": cannot publish: " + std::strerror(err));
  }
  std::rename(old.c_str(), a.c_str());
}

void RunFolderTransaction::Publish(nlohmann::json info, const std::vector<std::string>& keep) {
  if (published_) throw IoError(dir_ + ": published twice");
  info["format"] = "ftlab-manifest/1";
  info["created"] = NowUtc();
  info["files"] = ManifestFiles(staging_);
  const std::vector<std::string> fresh = Entries(staging_);
  // Again now, under the lock: the folder may have changed since the run began.
  const FolderClaim claim = ClaimOutputFolder(dir_, fresh, "output folder");
  auto kept = [&](const std::string& name) {
    return std::find(keep.begin(), keep.end(), name) != keep.end() &&
           std::find(fresh.begin(), fresh.end(), name) == fresh.end();
  };
  if (!claim.exists) {
    WriteFileAtomic(staging_ + "/manifest.json", info.dump(2) + "\n");
    if (std::rename(staging_.c_str(), dir_.c_str()) != 0) {
      throw IoError(dir_ + ": cannot publish: " + std::strerror(errno));
    }
    published_ = true;
    return;
  }
  if (claim.foreign.empty()) {
    // Only ftlab's files: one rename swaps the two folders, so no moment shows a mixed or
    // missing set. The new folder takes the old one's mode, owner and group.
    WriteFileAtomic(staging_ + "/manifest.json", info.dump(2) + "\n");
    if (chmod(staging_.c_str(), claim.mode) != 0 ||
        ((claim.uid != geteuid() || claim.gid != getegid()) &&
         chown(staging_.c_str(), claim.uid, claim.gid) != 0)) {
      throw IoError(dir_ + ": cannot give the new set the folder's mode and owner: " + std::strerror(errno));
    }
    for (const std::string& name : claim.ours) {
      if (!kept(name)) continue;
      if (std::rename((dir_ + "/" + name).c_str(), (staging_ + "/" + name).c_str()) != 0) {
        throw IoError(dir_ + "/" + name + ": cannot carry it over: " + std::strerror(errno));
      }
    }
    ExchangeFolders(staging_, dir_);
    published_ = true;
    // staging_ holds the old set now: remove only what ftlab made; anything that appeared
    // meanwhile goes back beside the new set, or stays where it is, named in a warning.
    bool left = false;
    for (const std::string& name : Entries(staging_)) {
      if (std::binary_search(claim.ours.begin(), claim.ours.end(), name)) {
        RemoveOurs(staging_ + "/" + name);
      } else if (std::rename((staging_ + "/" + name).c_str(), (dir_ + "/" + name).c_str()) != 0) {
        left = true;  // a name the new set took meanwhile
      }
    }
    if (rmdir(staging_.c_str()) != 0 && left) {
      // What is left is not ours to remove: kept under a name no clean-up of stale staging
      // folders matches, and named.
      const std::string kept = Parent(dir_) + "/" + Base(dir_) + ".kept-" + std::to_string(getpid());
      const bool moved = std::rename(staging_.c_str(), kept.c_str()) == 0;
      std::fprintf(stderr, "ftlab: %s: files that appeared during the run are kept in %s\n",
                   dir_.c_str(), moved ? kept.c_str() : staging_.c_str());
    }
    {
      std::lock_guard<std::mutex> lock(g_staging_mu);
      LiveStaging().erase(staging_);
    }
    staging_.clear();
    return;
  }
  // The user's own files are here: they stay as they are (same inode, bytes, mode, time), and
  // so does the folder. The old set's manifest goes first (the folder does not verify while
  // the artifacts are replaced one rename each), the new manifest last.
  std::remove((dir_ + "/manifest.json").c_str());
  for (const std::string& name : fresh) {
    const std::string from = staging_ + "/" + name, to = dir_ + "/" + name;
    struct stat st {};
    if (lstat(to.c_str(), &st) == 0) {
      if (renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) != 0) {
        throw IoError(to + ": cannot publish: " + std::strerror(errno));
      }
      RemoveOurs(from);  // the old artifact
    } else if (std::rename(from.c_str(), to.c_str()) != 0) {
      throw IoError(to + ": cannot publish: " + std::strerror(errno));
    }
  }
  for (const std::string& name : claim.ours) {
    if (name == "manifest.json" || kept(name)) continue;
    if (std::find(fresh.begin(), fresh.end(), name) == fresh.end()) RemoveOurs(dir_ + "/" + name);
  }
  WriteFileAtomic(dir_ + "/manifest.json", info.dump(2) + "\n");
  published_ = true;
}

void UpdateManifest(const std::string& dir, const std::vector<std::string>& changed,
                    const nlohmann::json& info) {
  nlohmann::json m = ReadManifestJson(dir);
  if (m.is_null()) {
    // No manifest before: it lists what ftlab just wrote, never a user's file beside it.
    m = {{"format", "ftlab-manifest/1"}, {"status", "unknown (no manifest before)"}};
    m["files"] = nlohmann::json::array();
  }
  {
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
    for (const std::string& c : changed) {
      for (const auto& f : EntriesOf(dir, c)) files.push_back(f);
    }
    SortByPath(&files);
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

void CheckManifest(const std::string& dir) { ReadManifestJson(dir); }

void CheckLatest(const std::string& base) {
  const std::string link = base + "/latest";
  std::error_code ec;
  const auto st = fs::symlink_status(link, ec);
  if (!fs::exists(st)) return;
  const fs::path target = fs::is_symlink(st) ? fs::read_symlink(link, ec) : fs::path();
  // ftlab's link names a sibling run folder, one component.
  if (!fs::is_symlink(st) || ec || target.has_parent_path() || target.empty()) {
    throw IoError(link + ": exists and is not ftlab's 'latest' link (expected a link to a run "
                  "folder beside it); ftlab does not replace it: move it away or give --out");
  }
}

void PointLatest(const std::string& base, const std::string& dir) {
  CheckLatest(base);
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
  if (fs::exists(fs::symlink_status(target, ec))) {
    // Only what ftlab made is replaced: listed in the folder's manifest.
    if (!ListedInManifest(dir, name)) {
      throw IoError(target + ": exists and was not made by ftlab (not in " + dir +
                    "/manifest.json); ftlab does not replace it");
    }
    if (renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
      throw IoError(target + ": cannot replace: " + std::strerror(errno));
    }
    RemoveOurs(fresh);  // now the old one
    return;
  }
  if (std::rename(fresh.c_str(), target.c_str()) != 0) {
    throw IoError(target + ": cannot replace: " + std::strerror(errno));
  }
}

}  // namespace ftlab
