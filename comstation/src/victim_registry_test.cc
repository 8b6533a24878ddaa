#include "saviour/comstation/victim_registry.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace saviour::comstation {
namespace {

VictimObservation Report(const std::string& id, const std::string& robot, double x, double y,
                         double confidence) {
  VictimObservation o;
  o.report_id = id;
  o.robot_id = robot;
  o.position = Vec2(x, y);
  o.confidence = confidence;
  o.evidence = 1;
  return o;
}

std::vector<uint8_t> FakeJpeg() { return {0xFF, 0xD8, 0xFF, 0xE0, 1, 2, 3, 0xFF, 0xD9}; }

TEST(VictimRegistryTest, ReportsOfTwoRobotsNearEachOtherAreOneVictim) {
  VictimRegistry registry({});
  auto a = registry.Add(Report("robot1/1", "robot1", 5.0, 5.0, 0.6));
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(a.value().created);
  auto b = registry.Add(Report("robot2/1", "robot2", 5.4, 5.2, 0.5));
  ASSERT_TRUE(b.ok());
  EXPECT_FALSE(b.value().created);
  EXPECT_EQ(a.value().victim_id, b.value().victim_id);
  const Victim* v = registry.Find(a.value().victim_id);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->robots, (std::set<std::string>{"robot1", "robot2"}));
  EXPECT_NEAR(v->confidence, 1 - 0.4 * 0.5, 1e-9);  // independent evidence
  EXPECT_NEAR(v->position.x(), (0.6 * 5.0 + 0.5 * 5.4) / 1.1, 1e-9);
  // Far away: another victim.
  auto c = registry.Add(Report("robot2/2", "robot2", 9.0, 1.0, 0.7));
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c.value().created);
  EXPECT_EQ(registry.victims().size(), 2u);
}

TEST(VictimRegistryTest, ReReportWithTheSameIdUpdatesInsteadOfAdding) {
  VictimRegistry registry({});
  auto a = registry.Add(Report("robot1/1", "robot1", 5.0, 5.0, 0.4));
  // The detector refined it by 2 m: still the same victim (same id), now at the new place.
  auto b = registry.Add(Report("robot1/1", "robot1", 7.0, 5.0, 0.9));
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a.value().victim_id, b.value().victim_id);
  const Victim* v = registry.Find(a.value().victim_id);
  EXPECT_NEAR(v->position.x(), 7.0, 1e-9);
  EXPECT_NEAR(v->confidence, 0.9, 1e-9);
  EXPECT_EQ(v->reports.size(), 1u);
}

TEST(VictimRegistryTest, ConfirmAndRejectAndUnknownIds) {
  VictimRegistry registry({});
  const std::string id = registry.Add(Report("robot1/1", "robot1", 1, 1, 0.5)).value().victim_id;
  const uint64_t before = registry.Find(id)->revision;
  ASSERT_TRUE(registry.Confirm(id).ok());
  EXPECT_EQ(registry.Find(id)->status, VictimStatus::kConfirmed);
  EXPECT_EQ(registry.Find(id)->confidence, 1.0);
  EXPECT_GT(registry.Find(id)->revision, before);
  ASSERT_TRUE(registry.Reject(id).ok());
  EXPECT_EQ(registry.Count(VictimStatus::kRejected), 1u);
  // A later report near a rejected victim joins it and it stays rejected.
  auto again = registry.Add(Report("robot2/7", "robot2", 1.2, 1.0, 0.8));
  EXPECT_EQ(again.value().victim_id, id);
  EXPECT_EQ(registry.Find(id)->status, VictimStatus::kRejected);
  EXPECT_FALSE(registry.Confirm("V99").ok());
  EXPECT_FALSE(registry.Reject("").ok());
}

TEST(VictimRegistryTest, MalformedReportsAreErrors) {
  VictimRegistry registry({});
  EXPECT_FALSE(registry.Add(Report("", "robot1", 1, 1, 0.5)).ok());
  EXPECT_FALSE(registry.Add(Report("robot1/1", "robot1", NAN, 1, 0.5)).ok());
  EXPECT_FALSE(registry.Add(Report("robot1/1", "robot1", 1, 1, INFINITY)).ok());
  EXPECT_FALSE(registry.Add(Report("robot1/1", "robot1", 1, 1, 1.5)).ok());
  EXPECT_TRUE(registry.victims().empty());
}

TEST(VictimRegistryTest, SnapshotsAreSavedAsJpegFilesAndBadOnesAreNot) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("victim_photos_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  VictimRegistry registry({1.0, dir.string(), 2});
  VictimObservation o = Report("robot1/1", "robot1", 1, 1, 0.5);
  o.jpeg = FakeJpeg();
  auto a = registry.Add(o);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a.value().photo, a.value().victim_id + "-1.jpg");
  EXPECT_EQ(std::filesystem::file_size(dir / a.value().photo), FakeJpeg().size());
  o.jpeg = {'n', 'o', 't', 'j', 'p', 'g'};
  std::string warning;
  auto b = registry.Add(o, &warning);
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b.value().photo.empty());
  EXPECT_NE(warning.find("not a JPEG"), std::string::npos);
  o.jpeg = FakeJpeg();
  ASSERT_TRUE(registry.Add(o).ok());
  ASSERT_TRUE(registry.Add(o).ok());  // beyond max_photos = 2
  EXPECT_EQ(registry.Find(a.value().victim_id)->photos.size(), 2u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saviour::comstation
