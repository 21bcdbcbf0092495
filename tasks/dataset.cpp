#include "tasks/dataset.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "sim/error.h"
#include "sim/files.h"
#include "sim/renderer.h"
#include "tasks/image_io.h"

namespace tudp::tasks {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json pose_xyzw(const sim::Pose& X) {
  const auto q = sim::quat_to_xyzw(sim::Quat(X.linear()));
  const Vec3 p = X.translation();
  return json::array({p.x(), p.y(), p.z(), q[0], q[1], q[2], q[3]});
}

sim::Pose pose_from(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 7 ||
      !std::all_of(j.begin(), j.end(), [](const json& x) { return x.is_number(); }))
    throw InputError(where + ": expected a pose [x, y, z, qx, qy, qz, qw]");
  return sim::make_pose(
      Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()),
      sim::quat_from_xyzw({j[3].get<double>(), j[4].get<double>(), j[5].get<double>(), j[6].get<double>()}));
}

json vec_json(const sim::VecX& v) {
  return json(std::vector<double>(v.data(), v.data() + v.size()));
}

void write_json(const fs::path& path, const json& j) {
  write_file_atomic(path, j.dump(1) + "\n");
}

json read_json(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw InputError("missing file '" + path.string() + "'");
  try {
    return json::parse(f);
  } catch (const json::exception& e) {
    throw InputError("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

// reads a required field, naming the file and the field when it is missing or of the wrong type
template <class T>
T field(const json& j, const char* key, const fs::path& file) {
  if (!j.contains(key)) throw InputError("'" + file.string() + "' has no field '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw InputError("'" + file.string() + "': field '" + key + "' has the wrong type");
  }
}

fs::path image_path(const fs::path& dir, const std::string& camera, const char* kind, int frame) {
  return dir / (camera + "_" + kind) / (std::to_string(frame) + ".png");
}

}  // namespace

Split parse_split(const std::string& name) {
  if (name == "train") return Split::kTrain;
  if (name == "val") return Split::kVal;
  if (name == "test") return Split::kTest;
  throw InputError("unknown split '" + name + "' (expected train, val or test)");
}

const char* to_string(Split split) {
  switch (split) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "val";
    case Split::kTest:
      return "test";
  }
  return "train";
}

Seed episode_seed(Seed base, const std::string& task, Split split, int k) {
  return seed_hash(base, task, {static_cast<std::uint64_t>(split), static_cast<std::uint64_t>(k)});
}

int episode_variation(Seed seed, int variations) {
  Rng rng(seed_hash(seed, "variation"));
  return static_cast<int>(rng.below(static_cast<std::uint64_t>(variations)));
}

fs::path episode_dir(const fs::path& root, const std::string& task, int k) {
  return root / task / ("episode" + std::to_string(k));
}

fs::path failure_path(const fs::path& root, const std::string& task, int k) {
  return root / task / ("episode" + std::to_string(k) + ".failed.json");
}

bool episode_done(const fs::path& root, const std::string& task, int k) {
  return fs::exists(episode_dir(root, task, k) / "meta.json") || fs::exists(failure_path(root, task, k));
}

void write_failure(const fs::path& root, const std::string& task, int k, const json& why) {
  fs::create_directories(root / task);
  const fs::path tmp = root / task / (".episode" + std::to_string(k) + ".failed.tmp");
  write_json(tmp, why);
  fs::rename(tmp, failure_path(root, task, k));
}

void write_episode(const fs::path& root, const EpisodeMeta& meta, const Demo& demo, sim::World& world,
                   sim::Renderer& renderer, const WriteOptions& options) {
  const fs::path final_dir = episode_dir(root, meta.task, meta.index);
  const fs::path tmp =
      root / meta.task / (".episode" + std::to_string(meta.index) + ".tmp" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);

  // the frames whose observations are stored: 0, the keyframes, and every n-th frame
  std::set<int> stored = {0};
  stored.insert(demo.keyframes.begin(), demo.keyframes.end());
  if (options.every_nth > 0) {
    for (int f = 0; f < static_cast<int>(demo.frames.size()); f += options.every_nth) stored.insert(f);
  }
  const sim::CameraRig rig = sim::make_camera_rig(options.cameras, options.image_size);
  for (const auto& cam : rig.cameras) {
    for (const char* kind : {"rgb", "depth", "mask"}) fs::create_directories(tmp / (cam.name + "_" + kind));
  }
  json observations = json::array();
  std::vector<sim::CameraFrame> frames;
  const sim::WorldState end_state = world.save_state();
  renderer.load(world);
  for (int f : stored) {
    // the state restores the frame's colours too (a pressed button); the renderer follows them
    world.restore_state(demo.states[static_cast<size_t>(f)]);
    renderer.render(world, rig, frames);
    json cams = json::array();
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const sim::CameraFrame& fr = frames[c];
      write_rgb_png(image_path(tmp, fr.camera, "rgb", f), fr.size, fr.rgb);
      write_depth_png(image_path(tmp, fr.camera, "depth", f), fr.size, fr.depth, fr.far_m);
      write_mask_png(image_path(tmp, fr.camera, "mask", f), fr.size, fr.mask);
      cams.push_back({{"name", fr.camera},
                      {"fx", fr.K.fx},
                      {"fy", fr.K.fy},
                      {"cx", fr.K.cx},
                      {"cy", fr.K.cy},
                      {"X_WC", pose_xyzw(fr.X_WC)},
                      {"near_m", fr.near_m},
                      {"far_m", fr.far_m}});
    }
    observations.push_back({{"frame", f}, {"cameras", cams}});
  }
  world.restore_state(end_state);

  json frames_json = json::array();
  for (const sim::RobotFrame& fr : demo.frames) {
    frames_json.push_back({{"t", fr.time_s},
                           {"q", vec_json(fr.q)},
                           {"qd", vec_json(fr.qd)},
                           {"fingers", {fr.finger_q[0], fr.finger_q[1]}},
                           {"tcp", pose_xyzw(fr.X_WT)},
                           {"gripper_open", fr.gripper_open}});
  }
  json actions = json::array();
  for (const sim::Action& a : demo.keyframe_actions) actions.push_back(a.to_array());
  write_json(tmp / "low_dim.json", {{"frames", frames_json},
                                    {"keyframes", demo.keyframes},
                                    {"actions", actions},
                                    {"action_layout", "x y z qx qy qz qw gripper_open ignore_collisions"},
                                    {"observations", observations}});
  write_json(tmp / "meta.json", {{"task", meta.task},
                                 {"split", to_string(meta.split)},
                                 {"index", meta.index},
                                 {"variation", meta.variation},
                                 {"seed", meta.seed.value},
                                 {"demo_seed", meta.demo_seed.value},
                                 {"tries", meta.tries},
                                 {"instructions", meta.instructions},
                                 {"image_size", options.image_size},
                                 {"cameras", options.cameras},
                                 {"generator", meta.generator},
                                 {"config", meta.config}});
  fs::remove_all(final_dir);
  fs::rename(tmp, final_dir);
}

namespace {

// meta.json: what the episode is, refused by name unless this generator wrote it
EpisodeMeta read_meta(const fs::path& meta_path) {
  EpisodeMeta m;
  const json meta = read_json(meta_path);
  m.task = field<std::string>(meta, "task", meta_path);
  m.split = parse_split(field<std::string>(meta, "split", meta_path));
  m.index = field<int>(meta, "index", meta_path);
  m.variation = field<int>(meta, "variation", meta_path);
  m.seed = Seed{field<std::uint64_t>(meta, "seed", meta_path)};
  m.demo_seed = Seed{field<std::uint64_t>(meta, "demo_seed", meta_path)};
  m.tries = field<int>(meta, "tries", meta_path);
  m.instructions = field<std::vector<std::string>>(meta, "instructions", meta_path);
  m.image_size = field<int>(meta, "image_size", meta_path);
  m.cameras = field<std::vector<std::string>>(meta, "cameras", meta_path);
  m.generator = field<std::string>(meta, "generator", meta_path);
  if (m.generator != kGeneratorVersion) {
    throw InputError("'" + meta_path.string() + "' was written by '" + m.generator + "', expected '" +
                     kGeneratorVersion + "'");
  }
  if (m.instructions.empty()) throw InputError("'" + meta_path.string() + "' has no instructions");
  m.config = meta.value("config", json::object());
  return m;
}

// low_dim.json's observations: each stored frame's cameras (intrinsics, pose, clip planes)
std::vector<ObservationRecord> read_observations(const json& low, const fs::path& low_path, int image_size) {
  std::vector<ObservationRecord> out;
  for (const json& o : field<json>(low, "observations", low_path)) {
    ObservationRecord r;
    r.frame = field<int>(o, "frame", low_path);
    for (const json& c : field<json>(o, "cameras", low_path)) {
      CameraRecord cr;
      cr.name = field<std::string>(c, "name", low_path);
      cr.K.fx = field<double>(c, "fx", low_path);
      cr.K.fy = field<double>(c, "fy", low_path);
      cr.K.cx = field<double>(c, "cx", low_path);
      cr.K.cy = field<double>(c, "cy", low_path);
      cr.K.width = cr.K.height = image_size;
      cr.X_WC = pose_from(field<json>(c, "X_WC", low_path), low_path.string() + ": X_WC");
      cr.near_m = field<double>(c, "near_m", low_path);
      cr.far_m = field<double>(c, "far_m", low_path);
      r.cameras.push_back(cr);
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace

Episode read_episode(const fs::path& dir) {
  Episode e;
  e.dir = dir;
  const fs::path meta_path = dir / "meta.json", low_path = dir / "low_dim.json";
  e.meta = read_meta(meta_path);
  const json low = read_json(low_path);
  for (const json& f : field<json>(low, "frames", low_path)) {
    sim::RobotFrame fr;
    fr.time_s = field<double>(f, "t", low_path);
    const auto q = field<std::vector<double>>(f, "q", low_path);
    const auto qd = field<std::vector<double>>(f, "qd", low_path);
    const auto fingers = field<std::vector<double>>(f, "fingers", low_path);
    if (q.size() != 7 || qd.size() != 7 || fingers.size() != 2) {
      throw InputError("'" + low_path.string() +
                       "': a frame needs 7 joint positions, 7 velocities and 2 fingers");
    }
    fr.q = Eigen::Map<const sim::VecX>(q.data(), 7);
    fr.qd = Eigen::Map<const sim::VecX>(qd.data(), 7);
    fr.finger_q[0] = fingers[0];
    fr.finger_q[1] = fingers[1];
    fr.opening = fingers[0] + fingers[1];
    fr.X_WT = pose_from(field<json>(f, "tcp", low_path), low_path.string() + ": tcp");
    fr.gripper_open = field<bool>(f, "gripper_open", low_path);
    e.frames.push_back(fr);
  }
  e.keyframes = field<std::vector<int>>(low, "keyframes", low_path);
  for (const json& a : field<json>(low, "actions", low_path)) {
    if (!a.is_array() || a.size() != 9 ||
        !std::all_of(a.begin(), a.end(), [](const json& x) { return x.is_number(); }))
      throw InputError("'" + low_path.string() + "': an action needs 9 numbers");
    const auto v = a.get<std::vector<double>>();
    std::array<double, 9> arr{};
    std::copy(v.begin(), v.end(), arr.begin());
    e.actions.push_back(sim::Action::from_array(arr));
  }
  if (e.actions.size() != e.keyframes.size()) {
    throw InputError("'" + low_path.string() + "': " + std::to_string(e.actions.size()) + " actions for " +
                     std::to_string(e.keyframes.size()) + " keyframes");
  }
  for (int k : e.keyframes) {
    if (k < 0 || k >= static_cast<int>(e.frames.size()))
      throw InputError("'" + low_path.string() + "': keyframe out of range");
  }
  e.observations = read_observations(low, low_path, e.meta.image_size);
  // every stored image is there and decodes at the stated size
  for (size_t i = 0; i < e.observations.size(); ++i) load_observation(e, i);
  return e;
}

ObservationImages load_observation(const Episode& e, size_t observation) {
  const ObservationRecord& o = e.observations.at(observation);
  ObservationImages out;
  const int size = e.meta.image_size;
  for (const CameraRecord& c : o.cameras) {
    ObservationImages::Camera cam;
    cam.rgb = read_rgb_png(image_path(e.dir, c.name, "rgb", o.frame), size);
    cam.depth = read_depth_png(image_path(e.dir, c.name, "depth", o.frame), size);
    cam.mask = read_mask_png(image_path(e.dir, c.name, "mask", o.frame), size);
    out.cameras.push_back(std::move(cam));
  }
  return out;
}

std::vector<fs::path> list_episodes(const fs::path& root, const std::string& task) {
  std::vector<std::pair<int, fs::path>> found;
  if (!fs::exists(root / task)) return {};
  for (const auto& entry : fs::directory_iterator(root / task)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.rfind("episode", 0) != 0) continue;
    if (!fs::exists(entry.path() / "meta.json")) continue;
    try {
      found.emplace_back(std::stoi(name.substr(7)), entry.path());
    } catch (const std::exception&) {
      continue;  // not one of ours
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& [k, p] : found) out.push_back(p);
  return out;
}

}  // namespace tudp::tasks
