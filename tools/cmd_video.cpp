// `tudp-bench video DATASET/<task>/episode<k>`: a demo as an MP4 (eval --video films rollouts).
#include <iostream>

#include "eval/video.h"
#include "sim/camera.h"
#include "sim/error.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

struct VideoArgs {
  std::string episode, out;
  eval::VideoOptions video;
};

int run_video(const VideoArgs& a) {
  namespace fs = std::filesystem;
  fs::path episode(a.episode);
  if (episode.filename().empty()) episode = episode.parent_path();  // a trailing slash
  const fs::path out =
      a.out.empty()
          ? fs::path(episode.parent_path().filename().string() + "_" + episode.filename().string() + ".mp4")
          : fs::path(a.out);
  if (out.extension() != ".mp4")
    throw InputError("--out '" + out.string() + "': expected a file name ending in .mp4");
  const int frames = eval::film_demo(episode, out, a.video, panda_urdf());
  std::cout << frames << " frames (" << frames / a.video.fps << " s at " << a.video.fps << " Hz) from the "
            << a.video.camera << " camera into " << out.string() << ", its first frame in "
            << eval::video_still_path(out).string() << "\n";
  return 0;
}

}  // namespace

void add_video_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("video", "a dataset's demo as an MP4 (DATASET/<task>/episode<k>)");
  auto a = std::make_shared<VideoArgs>();
  cmd->add_option("episode", a->episode, "the episode folder, DATASET/<task>/episode<k>")->required();
  cmd->add_option("--out", a->out, "the MP4 file (default: <task>_episode<k>.mp4 here)");
  cmd->add_option("--camera", a->video.camera, "the camera (" + sim::rig_camera_list() + ")");
  cmd->add_option("--size", a->video.size, "the image size in px (even)");
  cmd->callback([&action, a] { action = [a] { return run_video(*a); }; });
}

}  // namespace tudp::tools
