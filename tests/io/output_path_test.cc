#include "io/output_path.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "io/run_folder.h"
#include "render/video.h"
#include "test_util.h"

namespace ftlab {
namespace {

namespace fs = std::filesystem;

// Big-endian box header + payload, as the ISO base media file format lays boxes out.
std::string Box(const std::string& type, const std::string& payload) {
  const uint32_t n = static_cast<uint32_t>(8 + payload.size());
  std::string s;
  for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((n >> shift) & 0xff);
  return s + type + payload;
}

TEST(MadeByFtlab, RecognisesEachKindByItsSignatureOnly) {
  const std::string d = test::TempDir("made_by");
  const std::string junit = test::WriteFile(
      d + "/j.xml",
      "<?xml version=\"1.0\"?>\n<testsuites>\n  <testsuite name=\"ftlab check\" tests=\"1\">\n");
  const std::string other_xml =
      test::WriteFile(d + "/o.xml", "<?xml version=\"1.0\"?>\n<testsuites/>\n");
  const std::string frag =
      test::WriteFile(d + "/f.yaml", "# ftlab tune s.yaml --loop force\nk: 1\n");
  const std::string yaml = test::WriteFile(d + "/y.yaml", "# my notes\nk: 1\n");
  const std::string base = test::WriteFile(d + "/b.json", "{\"format\": \"ftlab-baseline/1\"}");
  const std::string part =
      test::WriteFile(d + "/part-1-of-2.json", "{\"format\": \"ftlab-sweep-part/1\"}");
  const std::string json = test::WriteFile(d + "/x.json", "{\"format\": \"mine\"}");
  const std::string bad_json = test::WriteFile(d + "/bad.json", "{\"format\": ");
  const std::string mp4 =
      test::WriteFile(d + "/v.mp4", Box("ftyp", "isom") + Box("mdat", "xx") +
                                        Box("moov", std::string("..") + kVideoHandler));
  const std::string users_mp4 = test::WriteFile(
      d + "/u.mp4", Box("ftyp", "isom") + Box("mdat", "xx") + Box("moov", "VideoHandler"));
  EXPECT_TRUE(MadeByFtlab(junit, MadeFile::kJunit));
  EXPECT_FALSE(MadeByFtlab(other_xml, MadeFile::kJunit));
  EXPECT_TRUE(MadeByFtlab(frag, MadeFile::kTuneFragment));
  EXPECT_FALSE(MadeByFtlab(yaml, MadeFile::kTuneFragment));
  EXPECT_TRUE(MadeByFtlab(base, MadeFile::kBaseline));
  EXPECT_FALSE(MadeByFtlab(part, MadeFile::kBaseline));
  EXPECT_TRUE(MadeByFtlab(part, MadeFile::kSweepPart));
  EXPECT_FALSE(MadeByFtlab(json, MadeFile::kSweepPart));
  EXPECT_FALSE(MadeByFtlab(bad_json, MadeFile::kBaseline));
  EXPECT_TRUE(MadeByFtlab(mp4, MadeFile::kVideo));
  EXPECT_FALSE(MadeByFtlab(users_mp4, MadeFile::kVideo));
  EXPECT_FALSE(MadeByFtlab(junit, MadeFile::kVideo));
  // A link to ftlab's own file is still a link: not followed.
  fs::create_symlink(junit, d + "/link.xml");
  EXPECT_FALSE(MadeByFtlab(d + "/link.xml", MadeFile::kJunit));
  EXPECT_FALSE(MadeByFtlab(d + "/missing.xml", MadeFile::kJunit));
}

TEST(ClaimOutputFile, AbsentOrFtlabsIsFineEverythingElseIsOneLine) {
  const std::string d = test::TempDir("claim_file");
  EXPECT_NO_THROW(ClaimOutputFile(d + "/new/deeper/j.xml", MadeFile::kJunit, "--junit"));
  EXPECT_TRUE(fs::is_directory(d + "/new/deeper"));  // the parent is made
  const std::string mine = test::WriteFile(d + "/mine.xml", "user's");
  mkfifo((d + "/fifo").c_str(), 0644);
  fs::create_directory(d + "/folder");
  fs::create_symlink("/dev/null", d + "/null");
  const std::string file = test::WriteFile(d + "/file", "x");
  for (const std::string& p : {mine, d + "/fifo", d + "/folder", d + "/null", file + "/under"}) {
    try {
      ClaimOutputFile(p, MadeFile::kJunit, "--junit");
      ADD_FAILURE() << p << " was accepted";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--junit"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  EXPECT_EQ(test::ReadFile(mine), "user's");
  EXPECT_THROW(ClaimOutputFile("", MadeFile::kJunit, "--junit"), IoError);
}

TEST(ClaimOutputFolder, SortsEntriesByTheManifestAndRefusesCollisions) {
  const std::string d = test::TempDir("claim_folder") + "/out";
  EXPECT_FALSE(ClaimOutputFolder(d, {"x"}, "--out").exists);
  fs::create_directories(d + "/plots");
  test::WriteFile(d + "/timeseries.csv", "t\n");
  test::WriteFile(d + "/plots/a.png", "png");
  test::WriteFile(d + "/notes.txt", "mine");
  test::WriteFile(d + "/part-1-of-2.json", "{\"format\": \"ftlab-sweep-part/1\"}");
  // No manifest: only the signed part is ftlab's.
  FolderClaim c = ClaimOutputFolder(d, {}, "--out");
  EXPECT_EQ(c.ours, std::vector<std::string>{"part-1-of-2.json"});
  EXPECT_EQ(c.foreign, (std::vector<std::string>{"notes.txt", "plots", "timeseries.csv"}));
  EXPECT_THROW(ClaimOutputFolder(d, {"timeseries.csv"}, "--out"), IoError);
  // The manifest lists timeseries.csv and plots/a.png: both become ftlab's.
  test::WriteFile(d + "/manifest.json",
                  "{\"format\": \"ftlab-manifest/1\", \"files\": [{\"path\": \"plots/a.png\"}, "
                  "{\"path\": \"timeseries.csv\"}]}");
  c = ClaimOutputFolder(d, {"timeseries.csv", "plots"}, "--out");
  EXPECT_EQ(c.ours, (std::vector<std::string>{"manifest.json", "part-1-of-2.json", "plots",
                                              "timeseries.csv"}));
  EXPECT_EQ(c.foreign, std::vector<std::string>{"notes.txt"});
  // A user's file added inside a listed folder makes the folder the user's too.
  test::WriteFile(d + "/plots/mine.png", "x");
  c = ClaimOutputFolder(d, {}, "--out");
  EXPECT_EQ(c.foreign, (std::vector<std::string>{"notes.txt", "plots"}));
  // A link or a file as the folder.
  fs::create_directory_symlink(d, d + ".link");
  EXPECT_THROW(ClaimOutputFolder(d + ".link", {}, "--out"), IoError);
  EXPECT_THROW(ClaimOutputFolder(d + "/notes.txt", {}, "--out"), IoError);
}

TEST(CheckMp4File, AWholeFileEndsWithItsLastBoxAndHasItsIndex) {
  const std::string d = test::TempDir("mp4");
  const std::string whole = Box("ftyp", "isom") + Box("mdat", "data") + Box("moov", "index");
  EXPECT_EQ(CheckMp4File(test::WriteFile(d + "/ok.mp4", whole)), "");
  // Cut anywhere: named as incomplete.
  for (size_t n : {size_t{0}, size_t{5}, size_t{12}, whole.size() - 1}) {
    const std::string p =
        test::WriteFile(d + "/cut" + std::to_string(n) + ".mp4", whole.substr(0, n));
    EXPECT_NE(CheckMp4File(p), "") << n;
  }
  // No moov (the trailer ffmpeg could not write).
  EXPECT_NE(CheckMp4File(test::WriteFile(d + "/nomoov.mp4", Box("ftyp", "isom") + Box("mdat", "x")))
                .find("moov"),
            std::string::npos);
  // Garbage after the last box.
  EXPECT_NE(CheckMp4File(test::WriteFile(d + "/tail.mp4", whole + "abc")), "");
}

TEST(RunFolderTransaction, AUsersFilesStayWithTheirInodeAndTheFolderItsMode) {
  const std::string d = test::TempDir("tx_keep") + "/out";
  fs::create_directories(d);
  chmod(d.c_str(), 01777);
  const std::string notes = test::WriteFile(d + "/report.md", "my report");
  struct stat before {};
  lstat(notes.c_str(), &before);
  for (int i = 0; i < 2; ++i) {
    RunFolderTransaction tx(d, "test", {"metrics.json"});
    test::WriteFile(tx.staging() + "/metrics.json", "{\"n\": " + std::to_string(i) + "}");
    tx.Publish({{"kind", "test"}});
  }
  struct stat after {};
  lstat(notes.c_str(), &after);
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  EXPECT_EQ(test::ReadFile(notes), "my report");
  struct stat folder {};
  lstat(d.c_str(), &folder);
  EXPECT_EQ(folder.st_mode & 07777, 01777);
  EXPECT_EQ(test::ReadFile(d + "/metrics.json"), "{\"n\": 1}");
  EXPECT_EQ(VerifyManifest(d), "");
  // Only ftlab's files: one rename swaps the set, and the folder keeps its mode.
  fs::remove(notes);
  {
    RunFolderTransaction tx(d, "test", {"metrics.json"});
    test::WriteFile(tx.staging() + "/metrics.json", "{\"n\": 2}");
    tx.Publish({{"kind", "test"}});
  }
  lstat(d.c_str(), &folder);
  EXPECT_EQ(folder.st_mode & 07777, 01777);
  EXPECT_EQ(VerifyManifest(d), "");
  int staging = 0;
  for (const auto& e : fs::directory_iterator(fs::path(d).parent_path())) {
    staging += e.path().filename().string().find(".staging-") != std::string::npos;
  }
  EXPECT_EQ(staging, 0);
}

}  // namespace
}  // namespace ftlab
