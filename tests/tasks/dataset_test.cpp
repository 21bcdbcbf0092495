#include "tasks/dataset.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "sim/error.h"
#include "tasks/generate.h"
#include "tests/sim/test_assets.h"

namespace tudp::tasks {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("tudp_dataset_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

GenerateOptions small(const fs::path& out, int workers) {
  GenerateOptions o;
  o.out = out;
  o.urdf = testing::panda_urdf();
  o.tasks = {"open_drawer", "push_buttons"};
  o.episodes = 3;
  o.workers = workers;
  o.write.image_size = 64;
  o.write.cameras = {"front", "wrist"};
  o.progress = false;
  return o;
}

std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << f.rdbuf();
    files[fs::relative(e.path(), root).string()] = bytes.str();
  }
  return files;
}

TEST(DatasetTest, OneAndTwoWorkersWriteTheSameBytes) {
  const fs::path a = scratch("w1"), b = scratch("w2");
  const GenerateReport ra = generate_demos(small(a, 1));
  generate_demos(small(b, 2));
  EXPECT_EQ(ra.written, 6);
  const auto sa = snapshot(a), sb = snapshot(b);
  EXPECT_GT(sa.size(), 6U * 10);
  EXPECT_TRUE(sa == sb) << "the datasets differ";
  // every episode reads back, with its observations at frame 0 and every keyframe
  for (const auto& task : {"open_drawer", "push_buttons"}) {
    const auto eps = list_episodes(a, task);
    ASSERT_EQ(eps.size(), 3U);
    const Episode e = read_episode(eps[0]);
    EXPECT_EQ(e.meta.task, task);
    EXPECT_EQ(e.observations.size(), e.keyframes.size() + 1);
    EXPECT_EQ(e.actions.size(), e.keyframes.size());
    const ObservationImages im = load_observation(e, 0);
    ASSERT_EQ(im.cameras.size(), 2U);
    EXPECT_EQ(im.cameras[0].rgb.size(), 64U * 64 * 3);
    // depth 0 where nothing was hit, as README says, and never the far plane itself
    const double far = e.observations[0].cameras[0].far_m;
    int nothing = 0, at_far = 0;
    for (const float d : im.cameras[0].depth) {
      nothing += d == 0.0F ? 1 : 0;
      at_far += d >= far - 0.001 ? 1 : 0;
    }
    EXPECT_GT(nothing, 0) << task << ": the front camera sees past the table";
    EXPECT_EQ(at_far, 0) << task << ": pixels at the far plane (" << far << " m)";
  }
  // a rerun finds everything complete and writes nothing
  const GenerateReport again = generate_demos(small(a, 2));
  EXPECT_EQ(again.written, 0);
  EXPECT_TRUE(snapshot(a) == sa);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(DatasetTest, KilledGeneratorIsCompletedByARerun) {
  const fs::path clean = scratch("clean"), killed = scratch("killed");
  generate_demos(small(clean, 1));
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    GenerateOptions o = small(killed, 2);
    generate_demos(o);
    _exit(0);
  }
  // kill it once the first episode is in place
  const auto t0 = std::chrono::steady_clock::now();
  while (list_episodes(killed, "open_drawer").empty() && list_episodes(killed, "push_buttons").empty() &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the workers die with it
  int complete = 0;
  for (const auto& t : {"open_drawer", "push_buttons"})
    complete += static_cast<int>(list_episodes(killed, t).size());
  EXPECT_LT(complete, 6) << "the kill came too late to test anything";
  // every episode the reader accepts is whole
  for (const auto& t : {"open_drawer", "push_buttons"}) {
    for (const auto& e : list_episodes(killed, t)) EXPECT_NO_THROW(read_episode(e));
  }
  const GenerateReport r = generate_demos(small(killed, 2));
  EXPECT_EQ(r.written + complete, 6);
  EXPECT_TRUE(snapshot(killed) == snapshot(clean))
      << "the completed dataset differs from an uninterrupted one";
  fs::remove_all(clean);
  fs::remove_all(killed);
}

std::string read_error(const fs::path& episode) {
  try {
    read_episode(episode);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DatasetTest, CorruptFilesAreReportedWithTheirPath) {
  const fs::path root = scratch("corrupt");
  GenerateOptions o = small(root, 1);
  o.tasks = {"open_drawer"};
  generate_demos(o);
  const auto eps = list_episodes(root, "open_drawer");
  ASSERT_EQ(eps.size(), 3U);
  // a truncated PNG
  const fs::path png = eps[0] / "front_rgb" / "0.png";
  fs::resize_file(png, fs::file_size(png) / 2);
  std::string msg = read_error(eps[0]);
  EXPECT_NE(msg.find(png.string()), std::string::npos) << msg;
  // a missing image
  fs::remove(eps[1] / "wrist_depth" / "0.png");
  msg = read_error(eps[1]);
  EXPECT_NE(msg.find((eps[1] / "wrist_depth" / "0.png").string()), std::string::npos) << msg;
  // a schema mismatch in low_dim.json
  const fs::path low = eps[2] / "low_dim.json";
  std::string text;
  {
    std::ifstream f(low);
    std::stringstream bytes;
    bytes << f.rdbuf();
    text = bytes.str();
  }
  text.replace(text.find("\"keyframes\""), 11, "\"keyframez\"");
  std::ofstream(low) << text;
  msg = read_error(eps[2]);
  EXPECT_NE(msg.find(low.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("keyframes"), std::string::npos) << msg;
  fs::remove_all(root);
}

// --approaches: episodes 2k and 2k + 1 are one scene (seed, variation) with two perturbed approaches;
// episode 2k's approach is the perturbed dataset's episode k, every other keyframe the same grasp
TEST(DatasetTest, SeveralApproachesShowOneSceneWithDifferentApproaches) {
  const fs::path once = scratch("approaches1"), twice = scratch("approaches2");
  GenerateOptions o = small(once, 2);
  o.tasks = {"open_drawer"};
  o.episodes = 2;
  o.write.every_nth = 0;
  o.demo.perturb_m = 0.03;
  generate_demos(o);
  o.out = twice;
  o.episodes = 4;
  o.approaches = 2;
  generate_demos(o);
  const auto one = list_episodes(once, "open_drawer"), two = list_episodes(twice, "open_drawer");
  ASSERT_EQ(one.size(), 2U);
  ASSERT_EQ(two.size(), 4U);
  int compared = 0;
  for (int scene = 0; scene < 2; ++scene) {
    const Episode base = read_episode(one[scene]);
    const Episode a = read_episode(two[2 * scene]), b = read_episode(two[2 * scene + 1]);
    EXPECT_EQ(a.meta.seed.value, base.meta.seed.value) << "scene " << scene;
    EXPECT_EQ(b.meta.seed.value, base.meta.seed.value) << "scene " << scene;
    EXPECT_EQ(b.meta.variation, base.meta.variation);
    EXPECT_EQ(b.meta.index, 2 * scene + 1);
    if (a.meta.tries != 1 || b.meta.tries != 1) continue;  // a retry is another scene
    ASSERT_EQ(a.actions.size(), base.actions.size());
    ASSERT_EQ(b.actions.size(), base.actions.size());
    EXPECT_EQ(a.actions[0].position, base.actions[0].position) << "draw 0 is the dataset's own";
    const sim::Vec3 d = b.actions[0].position - a.actions[0].position;
    EXPECT_GT(d.norm(), 0.002) << "scene " << scene << ": the second approach is another";
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 2 * 0.03 + 0.01);
    EXPECT_LT((b.actions[1].position - a.actions[1].position).norm(), 0.01) << "the same grasp";
    ++compared;
  }
  EXPECT_GE(compared, 1) << "scenes whose demos succeeded on their first try";
  o.demo.perturb_m = 0;
  o.out = scratch("approaches_bad");
  try {
    generate_demos(o);
    ADD_FAILURE() << "--approaches 2 without --perturb was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--perturb"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out)) << "nothing written for bad options";
  o.approaches = 1;
  o.demo.perturb_label = PerturbLabel::kIntended;
  try {
    generate_demos(o);
    ADD_FAILURE() << "--perturb-label intended without --perturb was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--perturb-label intended labels perturbed approaches: it needs --perturb M > 0");
  }
  EXPECT_FALSE(fs::exists(o.out)) << "nothing written for bad options";
  fs::remove_all(once);
  fs::remove_all(twice);
}

TEST(DatasetTest, SplitsNeverShareAnEpisodeSeed) {
  std::set<std::uint64_t> seen;
  for (Split s : {Split::kTrain, Split::kVal, Split::kTest}) {
    for (int k = 0; k < 100; ++k)
      EXPECT_TRUE(seen.insert(episode_seed(Seed{0}, "open_drawer", s, k).value).second);
  }
  EXPECT_THROW(parse_split("training"), InputError);
}

}  // namespace
}  // namespace tudp::tasks
