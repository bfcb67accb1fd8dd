// Bad nuScenes input gets an error that names the table, the row's token and the field.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "core/formats/nuscenes/dataset.hpp"
#include "tests/support/test_support.hpp"

namespace occloop::nuscenes {
namespace {

class BrokenDataset : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto root = testing::fixture("nuscenes-1frame");
    if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
    testing::copyTree(*root, dir_.path());
  }
  std::filesystem::path table(const std::string& name) const { return dir_.path() / "v1.0-mini" / (name + ".json"); }
  void replaceInTable(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = testing::readText(table(name));
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    testing::writeText(table(name), text);
  }
  testing::TempDir dir_;
};

TEST_F(BrokenDataset, MissingFieldNamesTableTokenAndField) {
  replaceInTable("sample_data", "\"filename\":", "\"file_name\":");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "sample_data.json", "row 0",
                            "token 2c65458849c3b0a317d8d6256b8c6f84", "missing field 'filename'");
}

TEST_F(BrokenDataset, WrongTypeNamesTheField) {
  replaceInTable("ego_pose", "\"timestamp\": 1532402927647951", "\"timestamp\": \"yesterday\"");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "ego_pose.json", "row 0",
                            "expected a 64-bit signed integer in field 'timestamp'");
}

// A timestamp past int64's range (or a float one past it) is an error, not a wrapped negative time.
TEST_F(BrokenDataset, IntegersOutOfRangeNameTheField) {
  replaceInTable("ego_pose", "\"timestamp\": 1532402927647951", "\"timestamp\": 18446744073709551615");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "ego_pose.json", "row 0",
                            "expected a 64-bit signed integer in field 'timestamp'");
  replaceInTable("ego_pose", "18446744073709551615", "1e300");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "ego_pose.json", "'timestamp'");
}

TEST_F(BrokenDataset, AFieldTwiceInARowIsAnError) {
  replaceInTable("sample_annotation", "\"num_lidar_pts\": 1,", "\"num_lidar_pts\": 1, \"num_lidar_pts\": 2,");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "sample_annotation.json",
                            "field 'num_lidar_pts' appears twice", "(row 0)");
}

// A row without a token is listed, not indexed silently.
TEST_F(BrokenDataset, AnEmptyTokenIsAProblem) {
  replaceInTable("log", "\"token\": \"", "\"token\": \"\", \"x\": \"");
  const Dataset ds = Dataset::load(dir_.path());
  std::string all;
  for (const auto& p : ds.problems()) all += p + "\n";
  EXPECT_NE(all.find("log: row 0 has an empty token"), std::string::npos) << all;
}

TEST_F(BrokenDataset, SyntaxErrorNamesTheTable) {
  replaceInTable("sample_annotation", "\"num_lidar_pts\": 1,", "\"num_lidar_pts\": 1,,");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "sample_annotation.json", "syntax error");
}

TEST_F(BrokenDataset, MissingTableFileNamesThePath) {
  std::filesystem::remove(table("instance"));
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "instance.json", "cannot open");
}

TEST_F(BrokenDataset, AbsentSensorFileNamesSampleDataAndPath) {
  const Dataset ds = Dataset::load(dir_.path());
  const SampleData& lidar = *ds.sampleDataOf(ds.tables().sample.front(), "LIDAR_TOP");
  std::filesystem::remove(dir_.path() / lidar.filename);
  OCCLOOP_EXPECT_THROW_WITH(ds.loadLidar(lidar), DatasetError, "sample_data 2c65458849c3b0a317d8d6256b8c6f84",
                            "file not found", "LIDAR_TOP");
  // With --check-files the loader lists it as a problem instead.
  DatasetOptions opts;
  opts.check_files = true;
  const Dataset checked = Dataset::load(dir_.path(), "v1.0-mini", opts);
  ASSERT_EQ(checked.problems().size(), 1u);
  EXPECT_NE(checked.problems()[0].find("file missing"), std::string::npos);
}

TEST_F(BrokenDataset, CheckedFilesThatAreFoldersPipesOrCutPointCloudsAreProblems) {
  const Dataset ds = Dataset::load(dir_.path());
  const SampleData& lidar = *ds.sampleDataOf(ds.tables().sample.front(), "LIDAR_TOP");
  const auto file = dir_.path() / lidar.filename;
  DatasetOptions opts;
  opts.check_files = true;
  const auto problems = [&] { return Dataset::load(dir_.path(), "v1.0-mini", opts).problems(); };
  ASSERT_TRUE(problems().empty());
  std::filesystem::resize_file(file, std::filesystem::file_size(file) - 3);  // a cut point
  ASSERT_EQ(problems().size(), 1u);
  EXPECT_NE(problems()[0].find("not a multiple of a point's 20 bytes"), std::string::npos) << problems()[0];
  EXPECT_NE(problems()[0].find(lidar.token.str()), std::string::npos);
  std::filesystem::remove(file);
  std::filesystem::create_directory(file);
  ASSERT_EQ(problems().size(), 1u);
  EXPECT_NE(problems()[0].find("names a folder"), std::string::npos) << problems()[0];
  std::filesystem::remove(file);
  ASSERT_EQ(::mkfifo(file.c_str(), 0600), 0);  // a pipe with no writer: a reader would wait forever
  ASSERT_EQ(problems().size(), 1u);
  EXPECT_NE(problems()[0].find("not a regular file"), std::string::npos) << problems()[0];
}

TEST_F(BrokenDataset, DanglingReferencesAreProblemsNotCrashes) {
  replaceInTable("sample_annotation", "\"instance_token\": \"3cc4f443c5d64865673008b6874bdad8\"",
                 "\"instance_token\": \"00000000000000000000000000000000\"");
  const Dataset ds = Dataset::load(dir_.path());
  ASSERT_FALSE(ds.problems().empty());
  EXPECT_NE(ds.problems()[0].find("instance_token 00000000000000000000000000000000 not in instance"),
            std::string::npos)
      << ds.problems()[0];
  OCCLOOP_EXPECT_THROW_WITH(ds.instance(Token::fromString("00000000000000000000000000000000")), DatasetError,
                            "instance: no row with token '00000000000000000000000000000000'");
}

// Every problem is listed, the load goes on: a negative box size, a zero quaternion, a dangling
// visibility and a calibrated sensor whose sensor is missing (which the key frames' ordering by
// channel used to trip over; its sample then has no LIDAR_TOP key frame, the fifth).
TEST_F(BrokenDataset, GeometryAndReferenceProblemsAreAllListed) {
  replaceInTable("sample_annotation", "   0.621,\n   0.669,", "   -0.621,\n   0.669,");
  replaceInTable("sample_annotation", "\"visibility_token\": \"4\"", "\"visibility_token\": \"9\"");
  replaceInTable("ego_pose", "   0.572032043007975,\n   -0.0016977767831313393,\n   0.011798001911690925,\n   -0.8201446619206935",
                 "   0,\n   0,\n   0,\n   0");
  replaceInTable("calibrated_sensor", "\"sensor_token\": \"247d2c4a18e3b80bbf2a36e8074afa45\"",
                 "\"sensor_token\": \"00000000000000000000000000000000\"");
  const Dataset ds = Dataset::load(dir_.path());
  std::string all;
  for (const auto& p : ds.problems()) all += p + "\n";
  EXPECT_EQ(ds.problemCount(), 5u) << all;
  for (const char* expected :
       {"sample ca9a282c9e77460f8360f564131a8af5: no LIDAR_TOP key frame in sample_data",
        "sample_annotation c36ec1cbabd42d6d375ad87a2640e322: size [-0.621, 0.669, 1.642] (allowed: positive, "
        "finite, at most 1e+07 m)",
        "sample_annotation c36ec1cbabd42d6d375ad87a2640e322: visibility_token 9 not in visibility",
        "ego_pose 9e4d8226b96b9b4907c268b9cb0a6dbb: rotation [0, 0, 0, 0] is not a unit quaternion",
        "calibrated_sensor d7b351c3677541b578992c1b69994eb7: sensor_token 00000000000000000000000000000000 "
        "not in sensor"}) {
    EXPECT_NE(all.find(expected), std::string::npos) << expected << "\n" << all;
  }
}

// A token field that holds an object or null is a wrong type (not an empty link), named like any.
TEST_F(BrokenDataset, AnObjectOrNullWhereATokenBelongsNamesTheField) {
  const std::string instance = "\"instance_token\": \"3cc4f443c5d64865673008b6874bdad8\"";
  replaceInTable("sample_annotation", instance,
                 "\"instance_token\": {\"token\": \"3cc4f443c5d64865673008b6874bdad8\"}");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "sample_annotation.json", "row 0",
                            "expected a token string in field 'instance_token'");
  replaceInTable("sample_annotation", "{\"token\": \"3cc4f443c5d64865673008b6874bdad8\"}", "null");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "sample_annotation.json", "not null",
                            "'instance_token'");
}

// prev / next that name their own row or no row, and a sample without a LIDAR_TOP key frame, are
// problems (info --strict fails on them), in each of the three linked tables.
TEST_F(BrokenDataset, SelfAndDanglingLinksAndAMissingLidarKeyFrameAreProblems) {
  const std::string sd = "2c65458849c3b0a317d8d6256b8c6f84";  // the LIDAR_TOP key frame
  replaceInTable("sample_data", "\"is_key_frame\": true,\n  \"height\": 0",
                 "\"is_key_frame\": false,\n  \"height\": 0");
  replaceInTable("sample_data", "\"next\": \"\"", "\"next\": \"" + sd + "\"");
  replaceInTable("sample_annotation", "\"prev\": \"\"", "\"prev\": \"11111111111111111111111111111111\"");
  replaceInTable("sample", "\"next\": \"\"", "\"next\": \"ca9a282c9e77460f8360f564131a8af5\"");
  const Dataset ds = Dataset::load(dir_.path());
  std::string all;
  for (const auto& p : ds.problems()) all += p + "\n";
  for (const std::string& expected :
       {"sample_data " + sd + ": next points at its own row",
        std::string("sample_annotation c36ec1cbabd42d6d375ad87a2640e322: prev "
                    "11111111111111111111111111111111 not in sample_annotation"),
        std::string("sample ca9a282c9e77460f8360f564131a8af5: next points at its own row"),
        std::string("sample ca9a282c9e77460f8360f564131a8af5: no LIDAR_TOP key frame in sample_data")}) {
    EXPECT_NE(all.find(expected), std::string::npos) << expected << "\n" << all;
  }
}

// A position no map holds (finite, but 1e308 m) is a problem like a NaN one.
TEST_F(BrokenDataset, AnAbsurdTranslationIsAProblem) {
  replaceInTable("ego_pose", "411.3039245605469", "1e308");
  const Dataset ds = Dataset::load(dir_.path());
  ASSERT_EQ(ds.problemCount(), 1u);
  EXPECT_NE(
      ds.problems()[0].find("ego_pose 9e4d8226b96b9b4907c268b9cb0a6dbb: translation is not finite or past"),
      std::string::npos)
      << ds.problems()[0];
}

// An empty sample table: the problems list the scene's chain, and asking for "the first sample"
// is an error naming the table's file, not a read past the end.
TEST_F(BrokenDataset, AnEmptySampleTableHasNoFirstSample) {
  testing::writeText(table("sample"), "[]");
  const Dataset ds = Dataset::load(dir_.path());
  EXPECT_GT(ds.problemCount(), 0u);
  OCCLOOP_EXPECT_THROW_WITH(ds.sampleOrFirst(""), DatasetError, "sample.json", "no rows");
  OCCLOOP_EXPECT_THROW_WITH(ds.sampleOrFirst("ca9a282c9e77460f8360f564131a8af5"), DatasetError,
                            "sample: no row");
}

// A FIFO (no writer) in a table's place is refused at once: a reader that opened it would wait.
TEST_F(BrokenDataset, AFifoInATablesPlaceIsRefused) {
  std::filesystem::remove(table("sample"));
  ASSERT_EQ(::mkfifo(table("sample").c_str(), 0600), 0);
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(dir_.path()), TableError, "sample.json", "not a regular file");
}

TEST(NuScenesDataset, MissingVersionFolderListsWhatExists) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load(*root, "v1.0-trainval"), DatasetError, "v1.0-trainval",
                            "no such version folder", "v1.0-mini");
  OCCLOOP_EXPECT_THROW_WITH(Dataset::load("/nonexistent/nuscenes"), DatasetError, "/nonexistent/nuscenes",
                            "does not exist");
}

TEST(NuScenesToken, ParsesHexAndLiteralsExactly) {
  const auto t = Token::fromString("ca9a282c9e77460f8360f564131a8af5");
  EXPECT_EQ(t.str(), "ca9a282c9e77460f8360f564131a8af5");
  EXPECT_EQ(Token::fromString("4").str(), "4");
  EXPECT_TRUE(Token::fromString("").empty());
  EXPECT_FALSE(Token::parse("this-text-is-far-too-long-to-be-a-token"));
  EXPECT_FALSE(Token::parse("CA9A282C9E77460F8360F564131A8AF5"));  // tokens are lower-case hex
  OCCLOOP_EXPECT_THROW_WITH(Token::fromString("not/a/token/at/all/really"), std::invalid_argument, "not a nuScenes token");
  EXPECT_EQ(Token::fromName("x"), Token::fromName("x"));
  EXPECT_NE(Token::fromName("x"), Token::fromName("y"));
  EXPECT_EQ(Token::fromName("x").str().size(), 32u);
}

}  // namespace
}  // namespace occloop::nuscenes
