// Provenance (engine/version.hpp): the commit stamped into every result file is the one the
// sources were at when this build was made, read at build time and not at configure time (a
// `cmake --build` after a commit once stamped the commit before).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/version.hpp"

TEST(Provenance, ResultsAreStampedWithTheCommitOfTheBuild) {
  const std::string cmd = std::string("git -C '") + DENSUS_SOURCE_DIR +
                          "' describe --always --dirty --tags 2>/dev/null";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  // Outside a git checkout (a source archive) the stamp says so. (Edit a tracked file between
  // the build and this test and the two differ in "-dirty": rebuild first.)
  EXPECT_EQ(std::string(densus::git_version()), out.empty() ? "unknown" : out);
}
