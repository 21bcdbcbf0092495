// Videos: eval --video films the first episodes of each task and a success and a failure where the
// first ones lack either, changes no record, films again what is missing; the report copies and links
// them; a demo films from its dataset episode and one that does not replay is refused by name.
#include "eval/video.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "eval/policies.h"
#include "eval/report.h"
#include "eval/rollout.h"
#include "sim/error.h"
#include "tasks/generate.h"
#include "tests/sim/test_assets.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tudp_video_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

// the scripted expert on episodes of an odd seed, nothing on the others: both outcomes, known from
// the records
class OddSeedsExpert : public EvalPolicy {
 public:
  OddSeedsExpert()
      : expert_(make_policy([] {
          PolicySpec spec;
          spec.policy = "oracle";
          return spec;
        }())) {}
  std::string method() const override { return "odd_seeds_expert"; }
  void begin(tasks::TaskEnv& env, Seed seed, int repeat) override {
    plays_ = seed.value % 2 == 1;
    expert_->begin(env, seed, repeat);
  }
  std::optional<PolicyAction> act(const PolicyStep& step) override {
    if (!plays_) return std::nullopt;
    return expert_->act(step);
  }
  bool settles() const override { return true; }

 private:
  std::unique_ptr<EvalPolicy> expert_;
  bool plays_ = false;
};

EvalOptions options(const fs::path& out, int video) {
  if (!find_policy("odd_seeds_expert")) {
    register_policy({"odd_seeds_expert", "Odd seeds", "the expert on odd seeds", false, false},
                    [](const PolicySpec&) { return std::make_unique<OddSeedsExpert>(); });
  }
  EvalOptions o;
  o.policy = "odd_seeds_expert";
  o.tasks = {"open_drawer", "push_buttons"};
  o.episodes = 6;
  o.workers = 2;
  o.out = out;
  o.urdf = testing::panda_urdf();
  o.progress = false;
  o.video.episodes = video;
  o.video.size = 96;
  return o;
}

std::map<std::pair<std::string, int>, bool> outcomes(const fs::path& run) {
  std::map<std::pair<std::string, int>, bool> out;
  for (const auto& r : read_records(run / "episodes.jsonl").records) out[{r.task, r.episode}] = r.success;
  return out;
}

std::string records_without_timings(const fs::path& run) {
  std::map<std::pair<std::string, int>, std::string> sorted;
  for (const auto& r : read_records(run / "episodes.jsonl").records) {
    nlohmann::json j = r;
    j.erase("wall_s");
    j.erase("inference_ms");
    j.erase("run");
    sorted[{r.task, r.episode}] = j.dump();
  }
  std::string all;
  for (const auto& [k, v] : sorted) all += v + "\n";
  return all;
}

std::string read_text(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(VideoTest, EvalFilmsTheFirstEpisodesAndASuccessAndAFailureWithoutChangingARecord) {
  const fs::path plain = scratch("plain"), filmed = scratch("filmed");
  run_evaluation(options(plain, 0));
  run_evaluation(options(filmed, 1));
  EXPECT_EQ(records_without_timings(filmed), records_without_timings(plain)) << "filming changed a record";
  EXPECT_FALSE(fs::exists(plain / "videos"));
  const auto result = outcomes(filmed);
  for (const std::string task : {"open_drawer", "push_buttons"}) {
    // episode 0, and the first episode of the outcome episode 0 lacks
    const bool first = result.at({task, 0});
    int other = -1;
    for (int k = 1; k < 6 && other < 0; ++k)
      if (result.at({task, k}) != first) other = k;
    ASSERT_GE(other, 1) << task << ": the seeds gave one outcome only; the test needs both";
    for (int k = 0; k < 6; ++k) {
      const bool want = k == 0 || k == other;
      EXPECT_EQ(fs::exists(episode_video_path(filmed, task, k)), want) << task << " episode " << k;
      EXPECT_EQ(fs::exists(video_still_path(episode_video_path(filmed, task, k))), want) << task << " " << k;
    }
    // the video reads back: 20 Hz, the image and its caption band, the last second held
    cv::VideoCapture in(episode_video_path(filmed, task, 0).string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(in.isOpened()) << task;
    EXPECT_NEAR(in.get(cv::CAP_PROP_FPS), 20.0, 1e-6);
    cv::Mat frame, first_frame;
    int frames = 0;
    while (in.read(frame)) {
      if (frames == 0) first_frame = frame.clone();
      ++frames;
    }
    EXPECT_GT(frames, 20) << task;
    EXPECT_EQ(first_frame.cols, 96);
    EXPECT_GT(first_frame.rows, 96) << "the caption band";
    const cv::Mat still = cv::imread(video_still_path(episode_video_path(filmed, task, 0)).string());
    EXPECT_EQ(still.cols, 96);
    EXPECT_EQ(still.rows, 96);
    EXPECT_GT(cv::mean(still)[0] + cv::mean(still)[1] + cv::mean(still)[2], 30.0) << "a black still";
  }
  // no temporary file is left
  for (const auto& e : fs::recursive_directory_iterator(filmed / "videos"))
    EXPECT_EQ(e.path().filename().string().rfind(".partial", 0), std::string::npos) << e.path();

  // a missing video is filmed again on the next eval; the records stay as they are
  const std::string before = read_text(filmed / "episodes.jsonl");
  fs::remove(episode_video_path(filmed, "push_buttons", 0));
  run_evaluation(options(filmed, 1));
  EXPECT_TRUE(fs::exists(episode_video_path(filmed, "push_buttons", 0)));
  EXPECT_EQ(read_text(filmed / "episodes.jsonl"), before);

  // the report copies one success and one failure per row and task and links them
  const fs::path report_dir = scratch("report");
  write_report(build_report({filmed}), report_dir);
  const std::string html = read_text(report_dir / "index.html");
  EXPECT_NE(html.find("multi-view: videos"), std::string::npos);
  int copied = 0;
  for (const auto& e : fs::recursive_directory_iterator(report_dir / "videos")) {
    if (e.path().extension() != ".mp4") continue;
    ++copied;
    EXPECT_NE(html.find(fs::relative(e.path(), report_dir).string()), std::string::npos) << e.path();
    EXPECT_TRUE(fs::exists(video_still_path(e.path())));
  }
  EXPECT_EQ(copied, 4);
  fs::remove_all(plain);
  fs::remove_all(filmed);
  fs::remove_all(report_dir);
}

TEST(VideoTest, BadVideoOptionsAreNamedBeforeAnyWork) {
  const fs::path out = scratch("bad");
  EvalOptions o = options(out, 1);
  o.video.camera = "fisheye";
  try {
    run_evaluation(o);
    ADD_FAILURE() << "an unknown camera was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--video-camera"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fisheye"), std::string::npos) << e.what();
  }
  o.video.camera = "side";
  o.video.size = 97;
  EXPECT_THROW(run_evaluation(o), InputError);
  EXPECT_FALSE(fs::exists(out));
}

TEST(VideoTest, ADemoFilmsFromItsEpisodeAndOneThatDoesNotReplayIsRefused) {
  const fs::path data = scratch("data");
  tasks::GenerateOptions g;
  g.out = data;
  g.urdf = testing::panda_urdf();
  g.tasks = {"push_buttons"};
  g.episodes = 1;
  g.write.image_size = 32;
  g.progress = false;
  tasks::generate_demos(g);
  const fs::path episode = tasks::episode_dir(data, "push_buttons", 0);
  const tasks::Episode stored = tasks::read_episode(episode);
  VideoOptions v;
  v.size = 64;
  const fs::path out = data / "demo.mp4";
  EXPECT_EQ(film_demo(episode, out, v, testing::panda_urdf()), static_cast<int>(stored.frames.size()));
  cv::VideoCapture in(out.string(), cv::CAP_FFMPEG);
  int frames = 0;
  for (cv::Mat f; in.read(f);) ++frames;
  EXPECT_EQ(frames, static_cast<int>(stored.frames.size()) + 20) << "every frame and the held last second";

  // another seed in meta.json: the script gives another demo, which is refused by name
  nlohmann::json meta = nlohmann::json::parse(read_text(episode / "meta.json"));
  meta["seed"] = meta["seed"].get<std::uint64_t>() + 1;
  std::ofstream(episode / "meta.json") << meta.dump(1);
  try {
    film_demo(episode, data / "other.mp4", v, testing::panda_urdf());
    ADD_FAILURE() << "a demo that does not replay was filmed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not replay"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(data / "other.mp4"));
  EXPECT_THROW(film_demo(data / "push_buttons", out, v, testing::panda_urdf()), InputError);
  fs::remove_all(data);
}

}  // namespace
}  // namespace tudp::eval
