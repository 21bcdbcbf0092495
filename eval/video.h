// Videos of episodes: the world seen from one camera at every control step of the arm's motion
// (20 Hz), with a caption band below the image (the instruction, the task, episode and step, and at
// the end the outcome), written as MP4 through OpenCV's FFMPEG backend: H.264 ("avc1", what browsers
// play) where the encoder is there, else MPEG-4 part 2 ("mp4v"). A video is written to a temporary
// name beside its file and renamed when finished, so a killed run leaves no half video under the
// final name; its first frame is kept as a PNG still beside it (FILE with .png).
//
// Gripper motion and settling are not control steps of the arm (sim/executor.h), so a video holds the
// arm's paths and jumps where the gripper closes; the last frame is held for a second with the outcome.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "sim/camera.h"
#include "sim/executor.h"

namespace tudp::sim {
class Renderer;
class World;
}  // namespace tudp::sim

namespace tudp::eval {

struct VideoOptions {
  // eval --video K: the first K episodes of each task (repeat 0), and where those hold no success
  // (or no failure) and a later episode does, the first such one too (filmed again once recorded)
  int episodes = 0;
  std::string camera = "side";  // one of sim::rig_camera_names(); side shows the arm and the scene
  int size = 256;               // px, the image (the caption band comes below it)
  double fps = 20.0;            // frames per second: the control rate (callers set it from the env)
};

// InputError naming the option (`flags` + "camera", + "size": "--video-" for eval's, "--" for the
// video command's) when the camera or the size is not one the renderer has, or the rate is not positive
void check_video_options(const VideoOptions& options, const std::string& flags = "--video-");

// where `eval --video` puts the video of a task's episode: RUN/videos/<task>/episode<k>.mp4
std::filesystem::path episode_video_path(const std::filesystem::path& run, const std::string& task,
                                         int episode);
// the still beside a video (its first frame): FILE with .png
std::filesystem::path video_still_path(const std::filesystem::path& video);

class EpisodeVideo {
 public:
  // Opens the temporary file beside `file` (its directory created). `renderer` must have the world
  // to be filmed loaded. InputError naming the file when no MP4 encoder opens it.
  EpisodeVideo(const std::filesystem::path& file, sim::Renderer& renderer, const VideoOptions& options);
  ~EpisodeVideo();  // an unfinished video's temporary file is removed
  EpisodeVideo(const EpisodeVideo&) = delete;
  EpisodeVideo& operator=(const EpisodeVideo&) = delete;

  // the caption from the next frame on: the instruction, and a status line below it
  // ("open_drawer, episode 3, step 2 / 25")
  void set_caption(std::string instruction, std::string status);
  // renders `world` and appends the frame
  void frame(const sim::World& world);
  // hooks that film every control step (`stop` passed through)
  sim::ExecutionHooks hooks(std::function<bool(const sim::World&)> stop = nullptr);
  // holds the last frame for a second under `outcome` (green when `success`, else red), writes the
  // still and renames the video into place. Nothing is written when no frame was filmed.
  void finish(const std::string& outcome, bool success);
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Films a dataset's demo (DATASET/<task>/episode<k>): the scripted demo run again from the episode's
// seed and generation settings (meta.json), checked against the stored one (the same successful try,
// the same frames), and every one of its frames rendered. Returns the number of frames. InputError
// naming the episode when it is not one, or when the replay differs from what the dataset holds.
int film_demo(const std::filesystem::path& episode, const std::filesystem::path& out,
              const VideoOptions& options, const std::filesystem::path& urdf);

}  // namespace tudp::eval
