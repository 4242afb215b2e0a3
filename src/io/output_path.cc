#include "io/output_path.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "io/input_file.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

// What lstat says `path` is, for the one line of a refusal.
std::string KindOf(const struct stat& st) {
  if (S_ISLNK(st.st_mode)) return "a symbolic link";
  if (S_ISDIR(st.st_mode)) return "a folder";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "a file";
}

// Up to `n` bytes from `offset` of a regular file (opened without following a link, never
// blocking on a FIFO that appeared since the lstat).
std::string ReadBytes(const std::string& path, off_t offset, size_t n) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return "";
  struct stat st {};
  std::string out;
  if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    out.resize(n);
    const ssize_t got = pread(fd, out.data(), n, offset);
    out.resize(got > 0 ? static_cast<size_t>(got) : 0);
  }
  close(fd);
  return out;
}

bool IsRegular(const std::string& path, struct stat* st) {
  return lstat(path.c_str(), st) == 0 && S_ISREG(st->st_mode);
}

// The "format" of a small JSON file, "" if it is none.
std::string JsonFormat(const std::string& path, size_t max_bytes) {
  struct stat st {};
  if (!IsRegular(path, &st) || static_cast<size_t>(st.st_size) > max_bytes) return "";
  try {
    const auto doc = nlohmann::json::parse(ReadBytes(path, 0, static_cast<size_t>(st.st_size)));
    return doc.is_object() ? doc.value("format", std::string()) : std::string();
  } catch (const std::exception&) {
    return "";
  }
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// An AtomicFile's or a render's temporary whose writer is gone: "<name>.<pid>-<n>.partial",
// ".<name>.<pid>.partial.mp4" or ".<name>.<pid>.partial" (frames). Kept while its writer lives.
bool StaleTemporary(const std::string& name) {
  // Strip every temporary suffix (a render's ".partial.mp4" inside its writer's ".partial.mp4").
  std::string stem = name;
  bool temporary = false;
  for (bool again = true; again;) {
    again = false;
    for (const char* suffix : {".partial.mp4", ".partial"}) {
      const size_t n = std::strlen(suffix);
      if (stem.size() > n && stem.compare(stem.size() - n, n, suffix) == 0) {
        stem.resize(stem.size() - n);
        temporary = again = true;
      }
    }
  }
  if (!temporary) return false;
  const size_t dot = stem.rfind('.');
  if (dot == std::string::npos) return false;
  std::string id = stem.substr(dot + 1);  // "<pid>-<k>" or "<pid>"
  const size_t dash = id.find('-');
  if (dash != std::string::npos) {
    if (dash + 1 == id.size() || id.find_first_not_of("0123456789", dash + 1) != std::string::npos) {
      return false;
    }
    id.resize(dash);
  }
  if (id.empty() || id.size() > 9 || id.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  const pid_t pid = static_cast<pid_t>(std::stol(id));
  return pid > 0 && kill(pid, 0) != 0 && errno == ESRCH;
}

struct Manifest {
  bool present = false;         // a manifest.json of ftlab's
  std::set<std::string> files;  // its listed paths
};

Manifest ReadManifest(const std::string& dir) {
  Manifest m;
  const std::string path = dir + "/manifest.json";
  struct stat st {};
  if (!IsRegular(path, &st) || static_cast<size_t>(st.st_size) > 64 * kMiB) return m;
  try {
    const auto doc = nlohmann::json::parse(ReadBytes(path, 0, static_cast<size_t>(st.st_size)));
    if (!doc.is_object() || doc.value("format", std::string()) != "ftlab-manifest/1") return m;
    for (const auto& f : doc.at("files")) m.files.insert(f.at("path").get<std::string>());
    m.present = true;
  } catch (const std::exception&) {
    m = Manifest();
  }
  return m;
}

// Every file under dir/name (recursively, links not followed) satisfies `ok`, and it holds one
// at least; a link, device or FIFO inside makes it foreign.
template <typename Ok>
bool AllFilesAre(const std::string& dir, const std::string& name, Ok ok) {
  std::error_code ec;
  size_t n = 0;
  for (auto it = fs::recursive_directory_iterator(dir + "/" + name, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const auto st = it->symlink_status(ec);
    if (ec) return false;
    if (fs::is_directory(st)) continue;
    if (!fs::is_regular_file(st)) return false;
    if (!ok(name + "/" + fs::relative(it->path(), dir + "/" + name).generic_string())) return false;
    ++n;
  }
  return !ec && n > 0;
}

bool IsOurs(const std::string& dir, const std::string& name, const Manifest& m) {
  const std::string path = dir + "/" + name;
  struct stat st {};
  if (lstat(path.c_str(), &st) != 0) return false;
  if (S_ISREG(st.st_mode)) {
    if (name == "manifest.json") return m.present;
    if (m.files.count(name)) return true;
    if (StartsWith(name, "part-") && StartsWith(JsonFormat(path, 256 * kMiB), "ftlab-sweep-part/"))
      return true;
    return StaleTemporary(name);
  }
  if (S_ISDIR(st.st_mode)) {
    if (AllFilesAre(dir, name, [&](const std::string& rel) { return m.files.count(rel) > 0; }))
      return true;
    // A study's shards: parts/<operation>/part-K-of-N.json, no manifest.
    if (name == "parts") {
      return AllFilesAre(dir, name, [&](const std::string& rel) {
        return StartsWith(fs::path(rel).filename().string(), "part-") &&
               StartsWith(JsonFormat(dir + "/" + rel, 256 * kMiB), "ftlab-sweep-part/");
      });
    }
    // A stale render's frames (".frames.<pid>.partial/"): only PNG frames inside.
    return StaleTemporary(name) && AllFilesAre(dir, name, [](const std::string&) { return true; });
  }
  return false;
}

}  // namespace

bool MadeByFtlab(const std::string& path, MadeFile kind) {
  struct stat st {};
  if (!IsRegular(path, &st)) return false;
  switch (kind) {
    case MadeFile::kJunit:
      return ReadBytes(path, 0, 512).find("<testsuite name=\"ftlab check\"") != std::string::npos;
    case MadeFile::kTuneFragment:
      return StartsWith(ReadBytes(path, 0, 64), "# ftlab tune ");
    case MadeFile::kBaseline:
      return JsonFormat(path, 64 * kMiB) == "ftlab-baseline/1";
    case MadeFile::kSweepPart:
      return StartsWith(JsonFormat(path, 256 * kMiB), "ftlab-sweep-part/");
    case MadeFile::kVideo: {
      // ffmpeg writes the moov box (with the track's handler) at the end of the file.
      const size_t tail = 4 * kMiB;
      const off_t from =
          st.st_size > static_cast<off_t>(tail) ? st.st_size - static_cast<off_t>(tail) : 0;
      const std::string head = ReadBytes(path, 0, 12);
      return head.size() == 12 && head.compare(4, 4, "ftyp") == 0 &&
             ReadBytes(path, from, tail).find(kVideoHandler) != std::string::npos;
    }
  }
  return false;
}

void ClaimOutputFile(const std::string& path, MadeFile kind, const std::string& what) {
  if (path.empty()) throw IoError(what + " '': expected a file name");
  CheckNameLength(path, what);
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      throw IoError(what + " " + path + ": is " + KindOf(st) +
                    "; ftlab writes only a new file or one it made before (give another path)");
    }
    if (!MadeByFtlab(path, kind)) {
      throw IoError(what + " " + path +
                    ": exists and was not made by ftlab; ftlab does not "
                    "replace it (remove it yourself or give another path)");
    }
    return;
  }
  if (errno != ENOENT)
    throw IoError(what + " " + path + ": cannot look at it: " + std::strerror(errno));
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  struct stat pst {};
  if (stat(parent.c_str(), &pst) == 0 && !S_ISDIR(pst.st_mode)) {
    throw IoError(what + " " + path + ": its parent " + parent.string() + " is " + KindOf(pst) +
                  ", not a folder");
  }
  MakeDirectories(parent.string());
}

FolderClaim ClaimOutputFolder(const std::string& dir, const std::vector<std::string>& writes,
                              const std::string& what) {
  if (dir.empty()) throw IoError(what + " '': expected a folder name");
  CheckNameLength(dir, what);
  FolderClaim c;
  struct stat st {};
  if (lstat(dir.c_str(), &st) != 0) {
    if (errno != ENOENT)
      throw IoError(what + " " + dir + ": cannot look at it: " + std::strerror(errno));
    return c;
  }
  if (S_ISLNK(st.st_mode)) {
    std::error_code ec;
    const auto target = fs::read_symlink(dir, ec);
    throw IoError(what + " " + dir + ": is a symbolic link" +
                  (ec ? std::string() : " (to " + target.string() + ")") +
                  "; give the folder itself as the output");
  }
  if (!S_ISDIR(st.st_mode)) {
    throw IoError(what + " " + dir + ": exists and is " + KindOf(st) +
                  ", not a folder (expected a "
                  "new folder or one ftlab wrote before)");
  }
  c.exists = true;
  c.mode = st.st_mode & 07777;
  c.uid = st.st_uid;
  c.gid = st.st_gid;
  const Manifest m = ReadManifest(dir);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    (IsOurs(dir, name, m) ? c.ours : c.foreign).push_back(name);
  }
  if (ec) throw IoError(what + " " + dir + ": cannot list: " + ec.message());
  std::sort(c.ours.begin(), c.ours.end());
  std::sort(c.foreign.begin(), c.foreign.end());
  for (const std::string& w : writes) {
    if (std::binary_search(c.foreign.begin(), c.foreign.end(), w)) {
      throw IoError(what + " " + dir + ": holds '" + w +
                    "', which ftlab did not make and would "
                    "replace; move it away or choose another folder");
    }
  }
  return c;
}

bool ListedInManifest(const std::string& dir, const std::string& name) {
  const Manifest m = ReadManifest(dir);
  return m.present && IsOurs(dir, name, m) && name != "manifest.json";
}

void RemoveOurs(const std::string& path) {
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (ec) return;
  if (fs::is_directory(st)) {
    // remove_all does not follow links inside; the claim found only files and folders there.
    fs::remove_all(path, ec);
  } else {
    fs::remove(path, ec);
  }
}

void RemoveStaleTemporaries(const std::string& dir, const std::string& prefix) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !StaleTemporary(name)) continue;
    const auto st = e.symlink_status(ec);
    if (fs::is_regular_file(st) ||
        (fs::is_directory(st) && AllFilesAre(dir, name, [](const std::string&) { return true; }))) {
      RemoveOurs(e.path().string());
    }
  }
}

void CheckNameLength(const std::string& path, const std::string& what) {
  const std::string name = fs::path(path).lexically_normal().filename().string();
  if (name.size() > kMaxOutputName) {
    throw IoError(what + " " + path.substr(0, 60) + "...: its name is " + std::to_string(name.size()) +
                  " bytes; expected at most " + std::to_string(kMaxOutputName) +
                  " (ftlab adds a temporary suffix, and a name has at most 255 bytes)");
  }
}

}  // namespace ftlab
