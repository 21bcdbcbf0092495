#include "eval/video.h"

#include <unistd.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

#include "sim/error.h"
#include "sim/files.h"
#include "sim/renderer.h"
#include "tasks/dataset.h"
#include "tasks/demo.h"
#include "tasks/registry.h"

namespace tudp::eval {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// the caption band below the image: two lines of text at a size that scales with the image
int band_height(int size) {
  return std::max(24, size / 6) & ~1;
}

// `text` drawn at (x, baseline y), shrunk until it fits `width`
void put_fitted(cv::Mat& img, const std::string& text, int x, int y, int width, double scale,
                const cv::Scalar& color) {
  int base = 0;
  for (; scale > 0.2; scale *= 0.9) {
    if (cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width <= width) break;
  }
  cv::putText(img, text, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

}  // namespace

void check_video_options(const VideoOptions& o, const std::string& flags) {
  const auto& names = sim::rig_camera_names();
  if (std::find(names.begin(), names.end(), o.camera) == names.end()) {
    throw InputError(flags + "camera must be one of " + sim::rig_camera_list() + ", not '" + o.camera + "'");
  }
  if (o.size < 64 || o.size > sim::kMaxImageSize || o.size % 2 != 0) {
    throw InputError(flags + "size must be even and in [64, " + std::to_string(sim::kMaxImageSize) +
                     "] px, not " + std::to_string(o.size));
  }
  if (o.episodes < 0)
    throw InputError("--video must be 0 or more episodes, not " + std::to_string(o.episodes));
  if (!(o.fps > 0)) throw InputError("a video's frame rate must be positive");
}

fs::path episode_video_path(const fs::path& run, const std::string& task, int episode) {
  return run / "videos" / task / ("episode" + std::to_string(episode) + ".mp4");
}

fs::path video_still_path(const fs::path& video) {
  fs::path p = video;
  return p.replace_extension(".png");
}

struct EpisodeVideo::Impl {
  fs::path file, partial;
  sim::Renderer* renderer = nullptr;
  VideoOptions options;
  sim::CameraRig rig;
  std::vector<sim::CameraFrame> frames;
  std::string instruction, status;
  cv::VideoWriter writer;
  cv::Mat canvas, still;
  int count = 0;
  bool finished = false;

  // the caption band redrawn under the image already in `canvas`
  void caption(const std::string& outcome = {}, bool success = false) {
    const int s = options.size, h = band_height(s);
    cv::Mat band = canvas(cv::Rect(0, s, s, h));
    band.setTo(cv::Scalar(24, 24, 24));
    const double scale = s / 640.0;
    const int pad = std::max(3, s / 64);
    put_fitted(canvas, instruction, pad, s + h * 4 / 10, s - 2 * pad, scale, {235, 235, 235});
    put_fitted(canvas, status, pad, s + h * 9 / 10 - 2, s - 2 * pad, scale, {170, 170, 170});
    if (!outcome.empty()) {
      const cv::Scalar color = success ? cv::Scalar(80, 200, 60) : cv::Scalar(60, 60, 230);  // BGR
      int base = 0;
      const double big = s / 320.0;
      const cv::Size t = cv::getTextSize(outcome, cv::FONT_HERSHEY_SIMPLEX, big, 2, &base);
      const cv::Point at((s - t.width) / 2, s / 8 + t.height);
      cv::rectangle(canvas, at + cv::Point(-pad, base + pad), at + cv::Point(t.width + pad, -t.height - pad),
                    cv::Scalar(255, 255, 255), cv::FILLED);
      cv::putText(canvas, outcome, at, cv::FONT_HERSHEY_SIMPLEX, big, color, 2, cv::LINE_AA);
    }
  }
};

EpisodeVideo::EpisodeVideo(const fs::path& file, sim::Renderer& renderer, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  check_video_options(options, "video ");
  Impl& m = *impl_;
  m.file = file;
  m.renderer = &renderer;
  m.options = options;
  m.rig = sim::make_camera_rig({options.camera}, options.size);
  if (file.has_parent_path()) create_output_directory(file.parent_path(), "video directory");
  // the temporary name keeps the extension: OpenCV picks the container from it
  m.partial = file.parent_path() / (".partial." + std::to_string(getpid()) + "." + file.filename().string());
  const cv::Size frame_size(options.size, options.size + band_height(options.size));
  for (const char* codec : {"avc1", "mp4v"}) {
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    try {
      if (m.writer.open(m.partial.string(), cv::CAP_FFMPEG, fourcc, options.fps, frame_size)) break;
    } catch (const cv::Exception&) {
    }
  }
  if (!m.writer.isOpened()) {
    throw InputError("cannot open an MP4 writer for '" + file.string() +
                     "' (neither H.264 nor MPEG-4 through OpenCV's FFMPEG backend)");
  }
  m.canvas = cv::Mat(frame_size, CV_8UC3, cv::Scalar(0, 0, 0));
}

EpisodeVideo::~EpisodeVideo() {
  if (impl_ && !impl_->finished) {
    impl_->writer.release();
    std::error_code ec;
    fs::remove(impl_->partial, ec);
  }
}

void EpisodeVideo::set_caption(std::string instruction, std::string status) {
  impl_->instruction = std::move(instruction);
  impl_->status = std::move(status);
}

int EpisodeVideo::frames() const {
  return impl_->count;
}

void EpisodeVideo::frame(const sim::World& world) {
  Impl& m = *impl_;
  sim::RenderOutputs outputs;
  outputs.depth = outputs.mask = outputs.points = false;
  m.renderer->render(world, m.rig, m.frames, outputs);
  const sim::CameraFrame& f = m.frames.front();
  const cv::Mat rgb(f.size, f.size, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
  cv::Mat image = m.canvas(cv::Rect(0, 0, f.size, f.size));
  cv::cvtColor(rgb, image, cv::COLOR_RGB2BGR);
  if (m.count == 0) m.still = image.clone();
  m.caption();
  m.writer.write(m.canvas);
  ++m.count;
}

sim::ExecutionHooks EpisodeVideo::hooks(std::function<bool(const sim::World&)> stop) {
  sim::ExecutionHooks h;
  h.on_control_step = [this](const sim::World& w) { frame(w); };
  h.stop = std::move(stop);
  return h;
}

void EpisodeVideo::finish(const std::string& outcome, bool success) {
  Impl& m = *impl_;
  if (m.count == 0) return;
  m.caption(outcome, success);
  for (int k = 0; k < static_cast<int>(m.options.fps); ++k) m.writer.write(m.canvas);
  m.writer.release();
  const fs::path still = video_still_path(m.file);
  const fs::path still_partial = m.partial.parent_path() / (m.partial.stem().string() + ".png");
  if (!cv::imwrite(still_partial.string(), m.still))
    throw InputError("cannot write '" + still.string() + "'");
  fs::rename(still_partial, still);
  fs::rename(m.partial, m.file);
  m.finished = true;
}

int film_demo(const fs::path& episode, const fs::path& out, const VideoOptions& options,
              const fs::path& urdf) {
  check_video_options(options, "--");
  if (!fs::exists(episode / "meta.json")) {
    throw InputError("'" + episode.string() +
                     "' is not a dataset episode (no meta.json): expected DATASET/<task>/episode<k>");
  }
  const tasks::Episode stored = tasks::read_episode(episode);
  const tasks::EpisodeMeta& meta = stored.meta;
  const json& cfg = meta.config;
  tasks::EnvConfig env_config;
  if (cfg.contains("physics_dt_s")) env_config.physics.time_step_s = cfg["physics_dt_s"].get<double>();
  if (cfg.contains("control_period_steps"))
    env_config.motion.control_period_steps = cfg["control_period_steps"].get<int>();
  tasks::DemoOptions demo_options;
  if (cfg.contains("demo_max_tries")) demo_options.max_tries = cfg["demo_max_tries"].get<int>();
  if (cfg.contains("demo_perturb_m")) demo_options.perturb_m = cfg["demo_perturb_m"].get<double>();
  if (cfg.contains("demo_perturb_label"))
    demo_options.perturb_label =
        parse_name(tasks::kPerturbLabelNames, cfg["demo_perturb_label"].get<std::string>(),
                   "episode '" + episode.string() + "': demo_perturb_label");
  const auto robot = std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(urdf));
  tasks::TaskEnv env(tasks::find_task(meta.task), robot, env_config);
  const std::optional<tasks::Demo> demo = tasks::record_demo(env, meta.variation, meta.seed, demo_options);
  if (!demo || demo->episode.seed != meta.demo_seed || demo->frames.size() != stored.frames.size()) {
    throw InputError("episode '" + episode.string() +
                     "' does not replay: the scripted demo from its seed gives " +
                     (demo ? std::to_string(demo->frames.size()) + " frames" : std::string("no demo")) +
                     " where the dataset holds " + std::to_string(stored.frames.size()) +
                     " (written by another version of tudp-bench: " + meta.generator + ")");
  }
  sim::Renderer renderer;
  renderer.load(env.world());
  VideoOptions v = options;
  v.fps = env_config.control_rate_hz();
  EpisodeVideo video(out, renderer, v);
  const int n = static_cast<int>(demo->states.size());
  int keyframe = 0;
  for (int i = 0; i < n; ++i) {
    while (keyframe < static_cast<int>(demo->keyframes.size()) && demo->keyframes[keyframe] <= i) ++keyframe;
    video.set_caption(meta.instructions.front(), meta.task + ", demo " + std::to_string(meta.index) +
                                                     ", keyframe " + std::to_string(keyframe) + " / " +
                                                     std::to_string(demo->keyframes.size()));
    env.world().restore_state(demo->states[i]);
    video.frame(env.world());
  }
  video.finish(demo->success.success ? "success" : "not solved", demo->success.success);
  return video.frames();
}

}  // namespace tudp::eval
