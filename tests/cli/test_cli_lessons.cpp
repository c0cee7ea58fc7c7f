// End-to-end tests of `magcone-cli lessons`: list in both languages, every lesson's checks
// hold in both (the same measured values, translated titles), the BROAD lesson skips with
// where to get the recording when the data folder lacks it, and bad names, actions and
// languages are usage errors (exit 2).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_support.hpp"

namespace {

using namespace magcone::test;

class CliLessons : public CliTest {};

// The lines of a check run that carry a verdict, without the title lines (which differ by
// language).
std::vector<std::string> verdict_lines(const std::string& out) {
  std::vector<std::string> lines;
  for (const std::string& l : split(out, '\n'))
    if (contains(l, "  step ")) lines.push_back(l);
  return lines;
}

TEST_F(CliLessons, ListShowsTwelveLessonsInEitherLanguage) {
  const Result en = cli({"lessons", "list"});
  ASSERT_EQ(en.status, 0) << describe(en);
  EXPECT_GE(split(en.out, '\n').size(), 12u);
  EXPECT_TRUE(contains(en.out, "cone-one-reading")) << en.out;
  EXPECT_TRUE(contains(en.out, "One reading, a cone of noses")) << en.out;
  const Result uk = cli({"lessons", "list", "--lang", "uk"});
  ASSERT_EQ(uk.status, 0) << describe(uk);
  EXPECT_TRUE(contains(uk.out, "конус невизначеності")) << uk.out;
  EXPECT_EQ(split(uk.out, '\n').size(), split(en.out, '\n').size());
}

TEST_F(CliLessons, EveryCheckHoldsInBothLanguages) {
  const Result en = cli({"lessons", "check"});
  ASSERT_EQ(en.status, 0) << describe(en);
  const Result uk = cli({"lessons", "check", "--lang=uk"});
  ASSERT_EQ(uk.status, 0) << describe(uk);
  EXPECT_FALSE(contains(en.out, "FAIL")) << en.out;
  const std::vector<std::string> a = verdict_lines(en.out), b = verdict_lines(uk.out);
  EXPECT_GE(a.size(), 24u) << en.out;
  ASSERT_EQ(a.size(), b.size());
  // The same checks and values; only a skipped replay's note is translated.
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!contains(a[i], "SKIP")) {
      EXPECT_EQ(a[i], b[i]);
    }
  }
  EXPECT_TRUE(contains(en.out, "checks: ")) << en.out;
  EXPECT_TRUE(contains(uk.out, "Стала Q робить фільтр надто впевненим")) << uk.out;
}

TEST_F(CliLessons, OneLessonByName) {
  const Result r = cli({"lessons", "check", "rest-rank-3"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "step 1/3 PASS rank.constant = 3, bound = 3")) << r.out;
  EXPECT_TRUE(contains(r.out, "3 checks: 3 passed, 0 failed, 0 skipped")) << r.out;
}

TEST_F(CliLessons, BroadLessonSkipsSayingWhereToGetTheRecording) {
  fs::create_directories(path("empty"));
  for (const char* lang : {"en", "uk"}) {
    const Result r = cli({"lessons", "check", "broad-magnet", "--lang", lang}, "MAGCONE_DATA=" + quote(path("empty")));
    ASSERT_EQ(r.status, 0) << describe(r);
    EXPECT_TRUE(contains(r.out, "SKIP")) << r.out;
    EXPECT_TRUE(contains(r.out, "broad/33_disturbed_attached_magnet_2cm.csv is not here")) << r.out;
    EXPECT_TRUE(contains(r.out, "github.com/dlaidig/broad")) << r.out;
    EXPECT_TRUE(contains(r.out, std::string(lang) == "uk" ? "Завантажте" : "Get BROAD")) << r.out;
    EXPECT_TRUE(contains(r.out, "0 failed, 2 skipped")) << r.out;
  }
}

TEST_F(CliLessons, BadNamesActionsAndLanguagesAreUsageErrors) {
  Result r = cli({"lessons", "check", "nope"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "unknown lesson 'nope' (lessons: cone-one-reading")) << r.err;
  r = cli({"lessons", "frob"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "lessons: unknown action 'frob'")) << r.err;
  r = cli({"lessons"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "give list, check [NAME] or schema")) << r.err;
  r = cli({"lessons", "list", "--lang", "de"});
  EXPECT_EQ(r.status, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "--lang: 'de' is not en or uk")) << r.err;
  r = cli({"lessons", "check", "rest-rank-3", "extra"});
  EXPECT_EQ(r.status, 2) << describe(r);
  r = cli({"lessons", "check", "rest-rank-3", "--seed", "x"});
  EXPECT_EQ(r.status, 2) << describe(r);
}

TEST_F(CliLessons, SchemaPrintsTheTable) {
  const Result r = cli({"lessons", "schema"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(r.out.rfind("| key | type | meaning |", 0), 0u) << r.out;
  EXPECT_TRUE(contains(r.out, "`steps[].check.kind`")) << r.out;
}

}  // namespace
