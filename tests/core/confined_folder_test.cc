#include "core/confined_folder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/temp_path.h"

namespace rsim {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

// A skill folder and, beside it, a folder it must not reach.
class ConfinedFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = testing::UniqueTempPath("rsim_confined");
    skill_ = base_ / "skill";
    outside_ = base_ / "outside";
    fs::create_directories(skill_ / "sub");
    fs::create_directories(outside_);
    Write(skill_ / "model.bin", "inside");
    Write(outside_ / "secret.bin", "outside");
  }
  void TearDown() override { fs::remove_all(base_); }
  static void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

  // The message of the InputError `fn` throws, or "" if it throws none.
  template <typename Fn>
  static std::string Refusal(Fn&& fn) {
    try {
      fn();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path base_, skill_, outside_;
};

TEST_F(ConfinedFolderTest, ReadsFilesAndLinksThatStayInside) {
  const ConfinedFolder folder(skill_);
  EXPECT_EQ(folder.Read("model.bin", 100), "inside");
  fs::create_symlink("model.bin", skill_ / "alias.bin");
  fs::create_symlink(skill_ / "model.bin", skill_ / "absolute.bin");  // absolute, still inside
  fs::create_symlink("../model.bin", skill_ / "sub" / "up.bin");      // `..` that stays inside
  EXPECT_EQ(folder.Read("alias.bin", 100), "inside");
  EXPECT_EQ(folder.Read("absolute.bin", 100), "inside");
  EXPECT_EQ(folder.Read("sub/up.bin", 100), "inside");
  EXPECT_EQ(folder.Resolve("sub/up.bin"), fs::canonical(skill_ / "model.bin"));
}

TEST_F(ConfinedFolderTest, TheFolderItselfMayBeReachedThroughALink) {
  fs::create_directory_symlink(skill_, base_ / "link_to_skill");
  const ConfinedFolder folder(base_ / "link_to_skill");
  EXPECT_EQ(folder.Read("model.bin", 100), "inside");
  EXPECT_EQ(folder.resolved(), fs::canonical(skill_));
}

TEST_F(ConfinedFolderTest, ALinkOutIsRefusedWithThePathAndWhereItPoints) {
  fs::create_symlink(outside_ / "secret.bin", skill_ / "model_link.bin");
  const ConfinedFolder folder(skill_);
  const std::string message = Refusal([&] { folder.Read("model_link.bin", 100); });
  EXPECT_THAT(message, AllOf(HasSubstr("resolves outside the skill folder"),
                             HasSubstr((skill_ / "model_link.bin").string()),
                             HasSubstr(fs::canonical(outside_ / "secret.bin").string()),
                             HasSubstr("expected a file inside the skill folder")));
}

TEST_F(ConfinedFolderTest, AChainOfLinksThroughDotDotIsFollowedToItsEnd) {
  // model.bin -> sub/hop -> ../../outside/secret.bin: each link looks local on its own.
  fs::remove(skill_ / "model.bin");
  fs::create_symlink("sub/hop", skill_ / "model.bin");
  fs::create_symlink("../../outside/secret.bin", skill_ / "sub" / "hop");
  const ConfinedFolder folder(skill_);
  EXPECT_THAT(Refusal([&] { folder.Read("model.bin", 100); }),
              AllOf(HasSubstr("resolves outside"), HasSubstr("secret.bin")));
}

TEST_F(ConfinedFolderTest, ADirectoryLinkOnTheWayIsCaught) {
  fs::create_directory_symlink(outside_, skill_ / "weights");
  const ConfinedFolder folder(skill_);
  EXPECT_THAT(Refusal([&] { folder.Read("weights/secret.bin", 100); }),
              HasSubstr("resolves outside"));
  EXPECT_THAT(Refusal([&] { folder.OpenDirectory("weights", false); }),
              AllOf(HasSubstr("resolves outside"), HasSubstr(fs::canonical(outside_).string())));
}

TEST_F(ConfinedFolderTest, ANamedPipeIsRefusedWithoutBlocking) {
  ASSERT_EQ(::mkfifo((skill_ / "pipe.bin").c_str(), 0644), 0);
  const ConfinedFolder folder(skill_);
  // Opening a FIFO for reading blocks until a writer comes: the check must not open it so.
  EXPECT_THAT(Refusal([&] { folder.Read("pipe.bin", 100); }),
              AllOf(HasSubstr("not a regular file"), HasSubstr("a named pipe")));
}

TEST_F(ConfinedFolderTest, DanglingLinksAndLoopsAreNamed) {
  fs::create_symlink("nowhere.bin", skill_ / "dangling.bin");
  fs::create_symlink("loop_b", skill_ / "loop_a");
  fs::create_symlink("loop_a", skill_ / "loop_b");
  const ConfinedFolder folder(skill_);
  EXPECT_THAT(Refusal([&] { folder.Read("dangling.bin", 100); }),
              AllOf(HasSubstr("does not exist"), HasSubstr("-> nowhere.bin")));
  EXPECT_THAT(Refusal([&] { folder.Read("loop_a", 100); }), HasSubstr("a loop of links"));
  EXPECT_THAT(Refusal([&] { folder.Read("missing.bin", 100); }), HasSubstr("no such file"));
}

TEST_F(ConfinedFolderTest, AFileOverTheLimitIsRefused) {
  const ConfinedFolder folder(skill_);
  EXPECT_THAT(Refusal([&] { folder.Read("model.bin", 3); }),
              AllOf(HasSubstr("file too large"), HasSubstr("got 6 bytes")));
}

TEST_F(ConfinedFolderTest, DirectoriesAreCreatedOnlyInside) {
  const ConfinedFolder folder(skill_);
  const UniqueFd made = folder.OpenDirectory("eval", true);
  EXPECT_TRUE(made.valid());
  EXPECT_TRUE(fs::is_directory(skill_ / "eval"));
  // A dangling link in place of the directory is not followed to create its target.
  fs::create_symlink(outside_ / "new_dir", skill_ / "records");
  EXPECT_THAT(Refusal([&] { folder.OpenDirectory("records", true); }),
              HasSubstr("does not lead to a directory"));
  EXPECT_FALSE(fs::exists(outside_ / "new_dir"));
}

TEST_F(ConfinedFolderTest, AReplaceableNameIsAFileOrALinkThatStaysInside) {
  const ConfinedFolder folder(skill_);
  const UniqueFd top = folder.OpenDirectory("", false);
  folder.CheckReplaceable(top.get(), "model.bin", "model.bin");  // a regular file
  folder.CheckReplaceable(top.get(), "absent.bin", "absent.bin");
  fs::create_symlink(outside_ / "secret.bin", skill_ / "record.json");
  EXPECT_THAT(Refusal([&] { folder.CheckReplaceable(top.get(), "record.json", "record.json"); }),
              AllOf(HasSubstr("resolves outside"), HasSubstr("secret.bin")));
  EXPECT_THAT(Refusal([&] { folder.CheckReplaceable(top.get(), "sub", "sub"); }),
              HasSubstr("a directory"));
}

TEST_F(ConfinedFolderTest, ANonDirectoryFolderIsAnInputError) {
  EXPECT_THAT(Refusal([&] { ConfinedFolder(skill_ / "model.bin"); }),
              HasSubstr("the skill folder is not a directory"));
}

}  // namespace
}  // namespace rsim
