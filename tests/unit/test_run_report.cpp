#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "core/io/atomic_file.h"
#include "core/io/run_report.h"

namespace bubblesim {

TEST(TestRunReport, RewritesACompleteDocumentPerFrame) {
  const std::string folder = ::testing::TempDir() + "bubblesim_report_" + std::to_string(getpid());
  ensureWritableFolder(folder);
  RunReport report(folder + "/report.json", {{"name", "t"}}, {{"cores", 2}});
  FrameRecord r;
  r.frame = 1;
  r.time = 0.5;
  r.wall_s = 0.01;
  r.substeps = 3;
  r.dt_limit = "capillary";
  r.stages = {{"projection", 0.004}};
  r.regions = {{0, "air", "gas", 0.75, {0.5, 0.8}, {0.0, 0.0}, 0.0, {}},
               {1, "bath", "liquid", 0.25, {0.5, 0.1}, {0.0, 0.1}, 2.0, {}}};
  r.file = folder + "/frame.0001.vdb";
  report.reserveRoom();
  report.addFrame(r);
  report.write();
  // Room for the last rewrite is held beside the report until the final write.
  const std::string reserve = folder + "/" + SpaceReserve::fileName();
  ASSERT_TRUE(std::filesystem::exists(reserve));
  EXPECT_GE(std::filesystem::file_size(reserve), std::filesystem::file_size(folder + "/report.json"));
  r.frame = 2;
  r.file.clear();
  report.addFrame(r);
  report.writeFinal("complete");
  EXPECT_FALSE(std::filesystem::exists(reserve));

  std::ifstream in(folder + "/report.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["status"], "complete");
  EXPECT_EQ(doc["scene"]["name"], "t");
  EXPECT_EQ(doc["machine"]["cores"], 2);
  ASSERT_EQ(doc["frames"].size(), 2u);
  const auto& row = doc["frames"][0];
  for (const char* key :
       {"frame", "time", "wall_s", "substeps", "dt_limit", "stages", "regions", "file"})
    EXPECT_TRUE(row.contains(key)) << key;
  EXPECT_EQ(row["dt_limit"], "capillary");
  EXPECT_EQ(row["stages"]["projection"], 0.004);
  EXPECT_EQ(row["regions"][1]["name"], "bath");
  EXPECT_EQ(row["regions"][1]["volume"], 0.25);
  EXPECT_EQ(row["regions"][1]["centroid"], nlohmann::json({0.5, 0.1}));
  EXPECT_EQ(row["regions"][1]["mean_velocity"][1], 0.1);
  EXPECT_EQ(row["regions"][1]["perimeter"], 2.0);
  EXPECT_FALSE(row["regions"][0].contains("perimeter"));
  EXPECT_TRUE(doc["frames"][1]["file"].is_null());
}

}  // namespace bubblesim
